<?xml version="1.0" encoding="UTF-8"?>
<additional>
    <busStop id="bs" lane="b_0" startPos="250" endPos="270"/>
</additional>
