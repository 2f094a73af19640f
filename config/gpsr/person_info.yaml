# What the current RoboCup@Home command set asks about a person ("tell me the name of the
# person at the bed"), and the words for it; reported under person_attr.
person_info:
  name: [name]
  pose: [pose, posture]
  gesture: [gesture]
