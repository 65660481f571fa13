<scene version="3.0.0">
    <sensor type="irradiancemeter">
        <string name="shape" value="right-wal"/>
    </sensor>
    <shape type="rectangle" id="right-wall"/>
</scene>
