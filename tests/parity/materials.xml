<?xml version="1.0"?>
<!-- Parity scene: conductor (named gold, and eta/k spectra), smooth dielectric (named IOR),
     a PLY pyramid, spectrum-valued reflectance, spot light, fov along y, matrix. Boxes float
     above the floor: coincident faces (a glass box standing on the floor) are ill-posed and each
     renderer resolves them differently. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="resx" value="64"/>
    <default name="resy" value="48"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <string name="fov_axis" value="y"/>
        <transform name="to_world"><lookat origin="0.5, 3.5, 5" target="0, 0.3, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$resx"/><integer name="height" value="$resy"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><spectrum name="reflectance" value="400:0.2, 500:0.6, 600:0.4, 700:0.8"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><translate z="-2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.7"/></bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="meshes/pyramid.ply"/>
        <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="-90"/><translate x="-1.2" z="0.2"/></transform>
        <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <matrix value="0.5 0 0 1.2  0 0.5 0 0.6  0 0 0.5 0.3  0 0 0 1"/>
        </transform>
        <bsdf type="dielectric"><string name="int_ior" value="bk7"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.4"/><rotate y="1" angle="30"/><translate x="0" y="0.45" z="-0.8"/></transform>
        <bsdf type="conductor">
            <spectrum name="eta" value="400:1.5, 700:0.3"/>
            <spectrum name="k" value="400:2.0, 700:4.0"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="1.5"/><rotate x="1" angle="90"/><translate y="4"/></transform>
        <emitter type="area"><rgb name="radiance" value="3, 3, 3"/></emitter>
    </shape>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="2, 3, 2" target="0, 0, 0" up="0, 1, 0"/></transform>
        <rgb name="intensity" value="30, 20, 10"/>
        <float name="cutoff_angle" value="25"/>
    </emitter>
</scene>
