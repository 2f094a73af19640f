# Another episode in the same arena and map (see episode_1.yaml for the fields).
taig_gpsr_scenario: 1
people:
  - {name: Charlie, gender: male, shirt: black, pose: standing, gesture: waving, location: entrance}
  - {name: Linda, gender: female, shirt: white, pose: sitting, gesture: raising their right arm, location: desk}
  - {name: Robert, gender: male, shirt: orange, pose: standing, gesture: pointing to the left, location: bookcase, answers: false}
objects:
  coke: counter
  teddy bear: couch
absent: []
