<?xml version="1.0" encoding="utf-8"?>
<!-- The Cornell box in Mitsuba 3 XML, built from analytic shapes: the bundled demo scene.
     Colours are Mitsuba's Cornell-box reflectances (sRGB), the light a warm area emitter.
     Render it with the first command of README.md. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="resx" value="256"/>
    <default name="resy" value="256"/>
    <default name="max_depth" value="8"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective" id="camera">
        <float name="fov" value="39.3077"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
            <integer name="seed" value="0"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$resx"/>
            <integer name="height" value="$resy"/>
        </film>
    </sensor>

    <bsdf type="twosided" id="white">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.885809, 0.698859, 0.666422"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="red">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.570068, 0.0430135, 0.0443706"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="green">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.105421, 0.37798, 0.076425"/>
        </bsdf>
    </bsdf>

    <!-- Walls: Mitsuba's rectangle spans [-1, 1]² in z = 0 with normal +z. -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate x="0" y="1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate x="0" y="0" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="left">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle" id="right">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- Boxes: Mitsuba's cube spans [-1, 1]³. -->
    <shape type="cube" id="short_box">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="-18"/>
            <translate x="0.33" y="-0.7" z="0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="tall_box">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/>
            <rotate y="1" angle="20"/>
            <translate x="-0.33" y="-0.4" z="-0.35"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- Ceiling light, facing down, just below the ceiling. -->
    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.23" y="0.19" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.78, 0.78, 0.78"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>
</scene>
