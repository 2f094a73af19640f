# Clothes colours and types of the current RoboCup@Home command set ("the person wearing a
# red shirt", "people wearing blue jackets"): each type of clothes and its plural.
colours: [blue, yellow, black, white, red, orange, gray, green]
clothes:
  t shirt: t shirts
  shirt: shirts
  blouse: blouses
  sweater: sweaters
  coat: coats
  jacket: jackets
