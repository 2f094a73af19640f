# Things a person may ask the robot to say, with the answer it gives.
# An answer may use {today}, {tomorrow}, {weekday}, {day_of_month} and {time}; the rest of it
# is said as written. An arena directory may replace this file with its own talk.yaml.
talk:
  - phrase: what day is today
    answer: "Today is {today}."
  - phrase: what day is tomorrow
    answer: "Tomorrow is {tomorrow}."
  - phrase: the day of the week
    answer: "It is {weekday}."
  - phrase: the day of the month
    answer: "It is the {day_of_month} of the month."
  - phrase: the time
    answer: "It is {time}."
  - phrase: something about yourself
    answer: "I am a service robot. I run my tasks as instruction graphs."
  - phrase: a joke
    answer: "Why did the robot cross the road? Its graph told it to."
  - phrase: your team's name
    answer: "My team is called TAIG."
  - phrase: your team's country
    answer: "My team comes from the United States."
  - phrase: your team's affiliation
    answer: "My team belongs to a university robotics lab."
