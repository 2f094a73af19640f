<?xml version="1.0" encoding="utf-8"?>
<gestures>
  <gesture name="waving"/>
  <gesture name="raising their left arm"/>
  <gesture name="raising their right arm"/>
  <gesture name="pointing to the left"/>
  <gesture name="pointing to the right"/>
</gestures>
