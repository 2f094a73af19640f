<?xml version="1.0" encoding="utf-8"?>
<!-- Eight categories, thirty objects. A plural that the usual English rules get wrong is
     given with the optional plural attribute. -->
<categories>
  <category name="fruit" defaultLocation="counter" room="kitchen">
    <object name="apple"/>
    <object name="orange"/>
    <object name="banana"/>
    <object name="pear"/>
  </category>
  <category name="drink" defaultLocation="storage table" room="dining room">
    <object name="coke"/>
    <object name="grape juice"/>
    <object name="water"/>
    <object name="milk"/>
  </category>
  <category name="snack" defaultLocation="side table" room="living room">
    <object name="crackers"/>
    <object name="chips"/>
    <object name="cookies"/>
    <object name="chocolate bar"/>
  </category>
  <category name="cutlery" defaultLocation="dining table" room="dining room">
    <object name="fork"/>
    <object name="spoon"/>
    <object name="knife" plural="knives"/>
  </category>
  <category name="cleaning supply" defaultLocation="cabinet" room="bathroom">
    <object name="sponge"/>
    <object name="soap"/>
    <object name="towel"/>
  </category>
  <category name="food" defaultLocation="fridge" room="kitchen">
    <object name="paprika"/>
    <object name="cereal"/>
    <object name="noodles"/>
    <object name="soup"/>
  </category>
  <category name="container" defaultLocation="sink" room="kitchen">
    <object name="bowl"/>
    <object name="cup"/>
    <object name="plate"/>
    <object name="tray"/>
  </category>
  <category name="toy" defaultLocation="nightstand" room="bedroom">
    <object name="ball"/>
    <object name="teddy bear"/>
    <object name="puzzle"/>
    <object name="doll"/>
  </category>
</categories>
