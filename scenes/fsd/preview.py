#!/usr/bin/env python3
"""Copies of the FSD scenes with a `perspective` camera and the `path` integrator instead of the
`irradiancemeter` and `bdpt` (how their geometry was checked before those plugins existed; still
the quickest way to look at a scene's geometry).

    python3 scenes/fsd/preview.py                 # writes scenes/fsd/preview/*.xml (git-ignored)
    cargo run -p babinet-cli --profile ci -- render scenes/fsd/preview/box-fig8-ring.xml -o out/ --spp 4

For every scene two copies: `box-*` looks into the open box from +z (the Cornell view), `screen-*`
looks at the aperture from the light's side along the optical axis (50 µm field at 11 mm scale),
where the aperture shows against the lit screen.
"""

import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
OUT = HERE / "preview"


def camera(origin, target, fov, res, mono):
    film_wl = '<string name="wavelength" value="550nm"/>' if mono else ""
    return f"""<sensor type="perspective">
        <float name="fov" value="{fov}"/>
        <float name="near_clip" value="1e-6"/>
        <transform name="to_world"><lookat origin="{origin}" target="{target}" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="{res}"/><integer name="height" value="{res}"/>{film_wl}</film>
    </sensor>"""


def main():
    OUT.mkdir(exist_ok=True)
    for x in sorted(HERE.glob("*.xml")):
        s = x.read_text()
        s = re.sub(
            r'<integrator type="bdpt">.*?</integrator>',
            '<integrator type="path"><integer name="max_depth" value="6"/></integrator>',
            s,
            flags=re.S,
        )
        s = s.replace('value="meshes/', 'value="../meshes/')
        fig1a = x.name.startswith("fig1a")
        half = 0.005 if fig1a else 0.0055
        screen_x = 0.0 if fig1a else half / 2
        views = {
            "box": camera(f"0, 0, {3.9 * half:.6g}", "0, 0, 0", 39.3077, 128, not fig1a),
            "screen": camera(f"{screen_x - 0.00475:.6g}, 0, 0", f"{screen_x:.6g}, 0, 0", 0.6, 200, not fig1a),
        }
        for name, cam in views.items():
            t = re.sub(r'<sensor type="irradiancemeter">.*?</sensor>', lambda _: cam, s, flags=re.S)
            (OUT / f"{name}-{x.name}").write_text(t)
            print(OUT.relative_to(HERE.parent.parent) / f"{name}-{x.name}")


if __name__ == "__main__":
    main()
