# The questions a guest may ask in a competition-layout arena (its Markdown files list none),
# with the answers the robot gives; an XML arena reads Questions.xml instead.
questions:
  - {q: "How many rooms does this house have?", a: "This house has six rooms."}
  - {q: "Which room has the bookcase?", a: "The bookcase is in the living room."}
  - {q: "What is the highest mountain in the world?", a: "Mount Everest, at 8849 metres."}
  - {q: "How many legs does a spider have?", a: "A spider has eight legs."}
  - {q: "What is the boiling point of water at sea level?", a: "One hundred degrees Celsius."}
  - {q: "Who wrote the play Hamlet?", a: "William Shakespeare wrote Hamlet."}
  - {q: "What is the largest planet of the solar system?", a: "Jupiter is the largest planet."}
  - {q: "How many minutes are there in a day?", a: "There are 1440 minutes in a day."}
  - {q: "Which gas do plants take in from the air?", a: "Plants take in carbon dioxide."}
  - {q: "What does a robot need to charge?", a: "Electricity, and a free socket."}
