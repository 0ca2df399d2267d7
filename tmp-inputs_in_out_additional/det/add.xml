<?xml version="1.0" encoding="utf-8"?>
<additional>
  
<e1Detector id="d1" lane="145354574_0" pos="20" freq="10" file="e1.xml"/></additional>