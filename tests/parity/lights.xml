<?xml version="1.0"?>
<!-- Parity scene: point and directional lights, blackbody area light on a disk, OBJ mesh with
     polygons and negative indices, sphere, diagonal field of view, defaults and substitution. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="resx" value="64"/>
    <default name="resy" value="64"/>
    <default name="wall" value="0.6"/>
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <string name="fov_axis" value="diagonal"/>
        <transform name="to_world"><lookat origin="0, 2, 4" target="0, 0.3, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$resx"/><integer name="height" value="$resy"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="grey"><float name="reflectance" value="$wall"/></bsdf>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="meshes/prism.obj"/>
        <transform name="to_world"><rotate y="1" angle="35"/><translate x="-0.8"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.5, 0.1"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.6, 0.3"/></bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.4"/><rotate x="1" angle="60"/><translate x="0" y="2" z="-1.5"/></transform>
        <emitter type="area">
            <spectrum name="radiance" type="blackbody">
                <float name="temperature" value="2500"/>
            </spectrum>
        </emitter>
    </shape>
    <emitter type="point">
        <point name="position" x="1.5" y="2.0" z="1.5"/>
        <rgb name="intensity" value="4, 4, 4"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="-0.3" y="-1" z="-0.4"/>
        <rgb name="irradiance" value="0.6, 0.5, 0.4"/>
    </emitter>
</scene>
