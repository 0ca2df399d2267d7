<?xml version="1.0" encoding="UTF-8"?>
<!-- Red for the first 60 s, then green. -->
<tlLogics>
    <tlLogic id="j" type="static" programID="stops" offset="0">
        <phase duration="60" state="r"/>
        <phase duration="300" state="G"/>
    </tlLogic>
</tlLogics>
