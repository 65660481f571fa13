<scene version="3.0.0">
    <shape type="disk" id="spot">
        <sensor type="irradiancemeter">
            <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
        </sensor>
    </shape>
</scene>
