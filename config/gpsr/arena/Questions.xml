<?xml version="1.0" encoding="utf-8"?>
<!-- Ten questions a guest may ask the robot, with the answers it gives. -->
<questions>
  <question><q>How many rooms does this house have?</q><a>This house has six rooms.</a></question>
  <question><q>Which room has the bookcase?</q><a>The bookcase is in the living room.</a></question>
  <question><q>What is the highest mountain in the world?</q><a>Mount Everest, at 8849 metres.</a></question>
  <question><q>How many legs does a spider have?</q><a>A spider has eight legs.</a></question>
  <question><q>What is the boiling point of water at sea level?</q><a>One hundred degrees Celsius.</a></question>
  <question><q>Who wrote the play Hamlet?</q><a>William Shakespeare wrote Hamlet.</a></question>
  <question><q>What is the largest planet of the solar system?</q><a>Jupiter is the largest planet.</a></question>
  <question><q>How many minutes are there in a day?</q><a>There are 1440 minutes in a day.</a></question>
  <question><q>Which gas do plants take in from the air?</q><a>Plants take in carbon dioxide.</a></question>
  <question><q>What does a robot need to charge?</q><a>Electricity, and a free socket.</a></question>
</questions>
