# The matching-game scene: the table, the deck and the simulated human partner.
# Positions are metres in the world frame; the table is centred on the origin and the robot
# sits on the -x side facing +x. Slots are numbered 1..2N row by row, row 1 farthest from the
# robot, left to right as the robot sees them (the numbers are printed on the table mat).
table:
  length: 0.80          # along x (robot -> human)
  width: 1.10           # along y
  height: 0.72
  rgba: [0.45, 0.45, 0.45, 1.0]
deck:
  n_pairs: 6
  columns: 4
  card_size: [0.085, 0.115]    # [along x, along y]
  thickness: 0.004
  gap: 0.045
  # Face colours, in the order pairs are dealt; at least n_pairs entries. The robots know the
  # palette (it is the game's deck), never where the colours lie.
  palette:
    red: [0.85, 0.10, 0.10]
    orange: [0.95, 0.50, 0.05]
    yellow: [0.90, 0.85, 0.10]
    green: [0.10, 0.65, 0.15]
    blue: [0.10, 0.25, 0.85]
    purple: [0.55, 0.15, 0.75]
    cyan: [0.10, 0.75, 0.80]
    magenta: [0.90, 0.15, 0.60]
  won_pile_offset: 0.30        # removed cards go beside the board, this far past its edge
floor_rgba: [0.30, 0.28, 0.26, 1.0]
seed: 7                        # shuffles the deck
human_partner:
  name: Alex
  reaction_s: 0.25             # delay before each hand movement
  memory_size: 4               # how many seen cards it remembers (0 = none)
  recall: 0.8                  # chance that a remembered card is recalled when useful
  seed: 11
game:
  abandon_after_s: 20.0        # no board change for this long while waiting ends the game
