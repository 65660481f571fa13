<scene version="3.0.0">
    <bsdf type="diffuse" id="white"/>
    <sensor type="irradiancemeter">
        <string name="shape" value="white"/>
    </sensor>
</scene>
