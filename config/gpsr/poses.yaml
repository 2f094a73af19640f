# Each pose and the words that name it (a value is reported as its pose).
poses:
  sitting: [sitting, seated, sitting down]
  standing: [standing, standing up]
  lying: [lying, lying down]
