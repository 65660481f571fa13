<scene version="3.0.0">
    <default name="refl" value="0.25"/>
    <include filename="materials.xml"/>
    <shape type="rectangle" id="floor">
        <ref id="gray"/>
    </shape>
</scene>
