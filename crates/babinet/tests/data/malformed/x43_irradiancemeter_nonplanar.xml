<scene version="3.0.0">
    <shape type="cube" id="box"/>
    <sensor type="irradiancemeter">
        <string name="shape" value="box"/>
    </sensor>
</scene>
