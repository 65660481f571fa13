<scene version="3.0.0">
    <!-- included: its <scene> root dissolves into the including scene -->
    <bsdf type="diffuse" id="gray">
        <float name="reflectance" value="$refl"/>
    </bsdf>
    <include filename="light.xml"/>
</scene>
