<?xml version="1.0" encoding="utf-8"?>
<!-- The default TAIG arena: a six-room house. isBeacon: a person may wait there;
     isPlacement: an object may lie there. The coat rack is neither. -->
<rooms>
  <room name="corridor">
    <location name="entrance" isBeacon="true"/>
    <location name="coat rack"/>
  </room>
  <room name="kitchen">
    <location name="counter" isBeacon="true" isPlacement="true"/>
    <location name="sink" isBeacon="true" isPlacement="true"/>
    <location name="fridge" isPlacement="true"/>
  </room>
  <room name="dining room">
    <location name="dining table" isBeacon="true" isPlacement="true"/>
    <location name="storage table" isPlacement="true"/>
  </room>
  <room name="living room">
    <location name="couch" isBeacon="true" isPlacement="true"/>
    <location name="side table" isPlacement="true"/>
    <location name="bookcase" isBeacon="true" isPlacement="true"/>
    <location name="tv stand" isPlacement="true"/>
  </room>
  <room name="bedroom">
    <location name="bed" isBeacon="true" isPlacement="true"/>
    <location name="desk" isBeacon="true" isPlacement="true"/>
    <location name="nightstand" isPlacement="true"/>
  </room>
  <room name="bathroom">
    <location name="cabinet" isBeacon="true" isPlacement="true"/>
  </room>
</rooms>
