<?xml version="1.0" encoding="utf-8"?>
<!--
  Cornell box in Mitsuba 3 XML (loads unmodified in Mitsuba 3 and in babinet).
  The room is [-1, 1]^3; walls are rectangles facing inward, the light is a small
  rectangle just below the ceiling facing down, the blocks are cubes.
  Colours: the classic Cornell measurements as used in Mitsuba's cbox scene.
  Override the sample count with -D spp=...
-->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="resx" value="256"/>
    <default name="resy" value="256"/>

    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>

    <sensor type="perspective" id="camera">
        <float name="fov" value="39.3077"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 0, 3.9" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$resx"/>
            <integer name="height" value="$resy"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="twosided" id="white">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="red">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="green">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="light_material">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.78, 0.78, 0.78"/>
        </bsdf>
    </bsdf>

    <shape type="rectangle" id="light">
        <transform name="to_world">
            <scale x="0.23" y="0.19" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="0.99" z="0"/>
        </transform>
        <ref id="light_material"/>
        <emitter type="area">
            <rgb name="radiance" value="18.387, 13.9873, 6.75357"/>
        </emitter>
    </shape>

    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate y="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="ceiling">
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate y="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <translate z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle" id="left_wall">
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle" id="right_wall">
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1"/>
        </transform>
        <ref id="green"/>
    </shape>

    <shape type="cube" id="tall_block">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/>
            <rotate y="1" angle="15"/>
            <translate x="-0.35" y="-0.4" z="-0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube" id="short_block">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="-18"/>
            <translate x="0.35" y="-0.7" z="0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
</scene>
