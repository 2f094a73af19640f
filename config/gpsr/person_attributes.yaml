# What ngpperson asks about a person, and the words for it. A person's name is asked with
# the nameperson command ("tell me the name of the person ..."), so it is not listed here.
person_attributes:
  gender: [gender, sex]
  pose: [pose, posture]
