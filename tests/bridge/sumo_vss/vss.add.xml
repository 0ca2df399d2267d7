<?xml version="1.0" encoding="UTF-8"?>
<additional>
    <!-- At t = 100 s the limit on e1 drops from 25 to 8 m/s. -->
    <variableSpeedSign id="sign" lanes="e1_0 e1_1">
        <step time="100" speed="8"/>
        <step time="250" speed="25"/>
    </variableSpeedSign>
</additional>
