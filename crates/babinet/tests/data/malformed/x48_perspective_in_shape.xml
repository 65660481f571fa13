<scene version="3.0.0">
    <shape type="rectangle">
        <sensor type="perspective"/>
    </shape>
</scene>
