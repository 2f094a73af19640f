<?xml version="1.0" encoding="utf-8"?>
<!-- Ten names; Charlie is listed under both genders. -->
<names>
  <name gender="female">Charlie</name>
  <name gender="female">Robin</name>
  <name gender="female">Jennifer</name>
  <name gender="female">Linda</name>
  <name gender="female">Mary</name>
  <name gender="male">Charlie</name>
  <name gender="male">Robert</name>
  <name gender="male">James</name>
  <name gender="male">John</name>
  <name gender="male">Michael</name>
  <name gender="male">William</name>
</names>
