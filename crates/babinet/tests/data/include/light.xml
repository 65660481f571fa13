<emitter type="point" id="bulb">
    <point name="position" x="0" y="2" z="0"/>
    <float name="intensity" value="3"/>
</emitter>
