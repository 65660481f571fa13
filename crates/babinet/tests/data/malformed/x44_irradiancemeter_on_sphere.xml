<scene version="3.0.0">
    <shape type="sphere" id="ball">
        <float name="radius" value="0.5"/>
        <sensor type="irradiancemeter"/>
    </shape>
</scene>
