# A GPSR episode in the default arena (config/gpsr/arena/ with config/gpsr/map.yaml): who is
# where, doing what, and the objects not at their category's default location.
# people: name (Names.xml; gender one of those it is listed under), gender, pose (poses.yaml),
# gesture (Gestures.xml, or none), location (a beacon); optional clothes (a colour and a type of
# clothes of clothes.yaml: "red shirt", or {colour: red, type: shirt}; "shirt: red" is a red
# shirt; left out, the person wears nothing the detector reads), helpful (answers yes) and
# answers (answers at all).
# objects: object -> placement, moving it from its default location; absent: objects left out.
taig_gpsr_scenario: 1
people:
  - {name: Robin, gender: female, clothes: red shirt, pose: sitting, gesture: waving, location: couch}
  - {name: James, gender: male, clothes: blue jacket, pose: standing, gesture: raising their left arm, location: counter}
  - {name: Mary, gender: female, clothes: {colour: green, type: sweater}, pose: lying, gesture: none, location: bed}
  - {name: John, gender: male, clothes: yellow t shirt, pose: standing, gesture: pointing to the right, location: dining table, helpful: false}
objects:
  apple: dining table
  cup: desk
absent: [tray]
