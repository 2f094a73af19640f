# Another episode in the same arena and map (see episode_1.yaml for the fields).
taig_gpsr_scenario: 1
people:
  - {name: Charlie, gender: male, clothes: black coat, pose: standing, gesture: waving, location: entrance}
  - {name: Linda, gender: female, clothes: white blouse, pose: sitting, gesture: raising their right arm, location: desk}
  - {name: Robert, gender: male, clothes: orange shirt, pose: standing, gesture: pointing to the left, location: bookcase, answers: false}
objects:
  coke: counter
  teddy bear: couch
absent: []
