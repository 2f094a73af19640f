# The home world of the default arena (config/gpsr/arena/): where its rooms, furniture and
# locations are, in metres, in the house frame (x east, y north, z up; yaw in radians).
# Rooms are axis-aligned rectangles [x0, y0, x1, y1] that share walls; a door is a gap of
# `width` in the wall two rooms share, centred at `at`. Each location of Locations.xml is a
# piece of furniture (`pose` [x, y, yaw] of its centre, `size` [length, depth, height]) or a
# bare spot (size height 0); a beacon also gives `spot` [x, y]: where a person waits there.
# `objects` gives each object of Objects.xml its size [x, y, z] (m), mass (kg) and colour.
# sim_robots.tasks.gpsr.house_map checks all of it against the arena and names what does not fit.
taig_house_map: 1
wall: {thickness: 0.1, height: 1.2}
start: {room: corridor, pose: [1.0, 1.0, 0.0]}
rooms:
  corridor: [0.0, 0.0, 2.0, 8.0]
  kitchen: [2.0, 0.0, 6.0, 4.0]
  dining room: [6.0, 0.0, 12.0, 4.0]
  living room: [2.0, 4.0, 6.0, 8.0]
  bedroom: [6.0, 4.0, 10.0, 8.0]
  bathroom: [10.0, 4.0, 12.0, 8.0]
doors:
  - {rooms: [corridor, kitchen], at: [2.0, 2.0], width: 1.0}
  - {rooms: [corridor, living room], at: [2.0, 6.0], width: 1.0}
  - {rooms: [kitchen, dining room], at: [6.0, 2.0], width: 1.0}
  - {rooms: [kitchen, living room], at: [4.0, 4.0], width: 1.0}
  - {rooms: [living room, bedroom], at: [6.0, 6.0], width: 1.0}
  - {rooms: [bedroom, bathroom], at: [10.0, 6.0], width: 1.0}
locations:
  entrance: {pose: [1.0, 7.3, 0.0], size: [0.8, 0.8, 0.0], spot: [1.0, 7.3]}
  coat rack: {pose: [0.3, 4.0, 0.0], size: [0.4, 0.4, 1.7]}
  counter: {pose: [3.8, 0.35, 0.0], size: [2.0, 0.6, 0.9], spot: [3.8, 1.2]}
  sink: {pose: [5.3, 0.35, 0.0], size: [0.8, 0.6, 0.9], spot: [5.3, 1.2]}
  fridge: {pose: [2.45, 3.5, 0.0], size: [0.7, 0.7, 0.85]}  # under the counter: its top is seen
  dining table: {pose: [9.0, 2.0, 0.0], size: [1.6, 0.9, 0.75], spot: [9.0, 3.0]}
  storage table: {pose: [11.6, 2.0, 1.5708], size: [1.2, 0.5, 0.75]}
  couch: {pose: [4.0, 7.5, 0.0], size: [2.0, 0.9, 0.45], spot: [4.0, 6.6]}
  side table: {pose: [2.5, 7.5, 0.0], size: [0.5, 0.5, 0.5]}
  bookcase: {pose: [5.75, 4.9, 1.5708], size: [1.0, 0.35, 1.8], spot: [5.0, 5.1]}
  tv stand: {pose: [5.0, 4.3, 0.0], size: [1.0, 0.4, 0.5]}
  bed: {pose: [8.3, 7.15, 0.0], size: [2.0, 1.6, 0.5], spot: [8.3, 5.9]}
  desk: {pose: [9.3, 4.35, 0.0], size: [1.2, 0.6, 0.75], spot: [9.3, 5.1]}
  nightstand: {pose: [6.8, 7.7, 0.0], size: [0.45, 0.45, 0.55]}
  cabinet: {pose: [11.5, 7.75, 0.0], size: [0.8, 0.4, 0.8], spot: [11.5, 7.0]}
objects:
  apple: {size: [0.08, 0.08, 0.08], mass: 0.2, rgba: [0.8, 0.1, 0.1, 1]}
  orange: {size: [0.09, 0.09, 0.09], mass: 0.25, rgba: [1.0, 0.55, 0.0, 1]}
  banana: {size: [0.2, 0.05, 0.05], mass: 0.15, rgba: [0.95, 0.9, 0.2, 1]}
  pear: {size: [0.07, 0.07, 0.11], mass: 0.18, rgba: [0.6, 0.8, 0.2, 1]}
  coke: {size: [0.066, 0.066, 0.12], mass: 0.35, rgba: [0.7, 0.0, 0.0, 1]}
  grape juice: {size: [0.08, 0.08, 0.25], mass: 1.0, rgba: [0.4, 0.1, 0.4, 1]}
  water: {size: [0.07, 0.07, 0.22], mass: 0.5, rgba: [0.6, 0.8, 1.0, 1]}
  milk: {size: [0.09, 0.09, 0.2], mass: 1.0, rgba: [0.95, 0.95, 0.95, 1]}
  crackers: {size: [0.2, 0.06, 0.25], mass: 0.3, rgba: [0.9, 0.7, 0.3, 1]}
  chips: {size: [0.18, 0.08, 0.25], mass: 0.15, rgba: [0.9, 0.2, 0.2, 1]}
  cookies: {size: [0.15, 0.05, 0.2], mass: 0.25, rgba: [0.5, 0.3, 0.1, 1]}
  chocolate bar: {size: [0.15, 0.07, 0.015], mass: 0.1, rgba: [0.35, 0.2, 0.1, 1]}
  fork: {size: [0.19, 0.025, 0.01], mass: 0.04, rgba: [0.75, 0.75, 0.75, 1]}
  spoon: {size: [0.17, 0.035, 0.01], mass: 0.04, rgba: [0.8, 0.8, 0.8, 1]}
  knife: {size: [0.22, 0.02, 0.01], mass: 0.06, rgba: [0.7, 0.7, 0.7, 1]}
  sponge: {size: [0.1, 0.07, 0.03], mass: 0.02, rgba: [1.0, 0.9, 0.2, 1]}
  soap: {size: [0.09, 0.06, 0.03], mass: 0.12, rgba: [0.9, 0.6, 0.8, 1]}
  towel: {size: [0.3, 0.2, 0.05], mass: 0.3, rgba: [0.2, 0.5, 0.8, 1]}
  paprika: {size: [0.08, 0.08, 0.1], mass: 0.15, rgba: [0.9, 0.1, 0.0, 1]}
  cereal: {size: [0.2, 0.07, 0.3], mass: 0.5, rgba: [0.9, 0.8, 0.4, 1]}
  noodles: {size: [0.15, 0.1, 0.04], mass: 0.1, rgba: [0.95, 0.85, 0.6, 1]}
  soup: {size: [0.075, 0.075, 0.11], mass: 0.4, rgba: [0.8, 0.3, 0.1, 1]}
  bowl: {size: [0.15, 0.15, 0.06], mass: 0.3, rgba: [0.9, 0.9, 0.85, 1]}
  cup: {size: [0.08, 0.08, 0.1], mass: 0.25, rgba: [0.2, 0.3, 0.8, 1]}
  plate: {size: [0.25, 0.25, 0.02], mass: 0.4, rgba: [0.95, 0.95, 0.95, 1]}
  tray: {size: [0.4, 0.3, 0.02], mass: 0.6, rgba: [0.5, 0.35, 0.2, 1]}
  ball: {size: [0.12, 0.12, 0.12], mass: 0.1, rgba: [0.1, 0.6, 0.2, 1]}
  teddy bear: {size: [0.15, 0.12, 0.25], mass: 0.3, rgba: [0.6, 0.4, 0.2, 1]}
  puzzle: {size: [0.25, 0.2, 0.05], mass: 0.35, rgba: [0.3, 0.3, 0.9, 1]}
  doll: {size: [0.08, 0.06, 0.3], mass: 0.2, rgba: [0.95, 0.6, 0.7, 1]}
