<shape type="sphere">
</shape>
