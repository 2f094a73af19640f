# A GPSR episode in the default arena (config/gpsr/arena/ with config/gpsr/map.yaml): who is
# where, doing what, and the objects not at their category's default location.
# people: name (Names.xml; gender one of those it is listed under), gender, shirt (a colour of
# sim_robots.tasks.gpsr.scenario.SHIRT_COLOURS), pose (poses.yaml), gesture (Gestures.xml, or
# none), location (a beacon); optional helpful (answers yes) and answers (answers at all).
# objects: object -> placement, moving it from its default location; absent: objects left out.
taig_gpsr_scenario: 1
people:
  - {name: Robin, gender: female, shirt: red, pose: sitting, gesture: waving, location: couch}
  - {name: James, gender: male, shirt: blue, pose: standing, gesture: raising their left arm, location: counter}
  - {name: Mary, gender: female, shirt: green, pose: lying, gesture: none, location: bed}
  - {name: John, gender: male, shirt: yellow, pose: standing, gesture: pointing to the right, location: dining table, helpful: false}
objects:
  apple: dining table
  cup: desk
absent: [tray]
