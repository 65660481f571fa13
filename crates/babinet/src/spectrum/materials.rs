//! Named optical materials: dielectric IORs and conductor complex IOR spectra (Mitsuba 3 names).

use super::Spectrum;

/// Mitsuba 3's named dielectric IORs (`include/mitsuba/render/ior.h`, `ior_data`: "many values
/// from Hecht, Optics, 4th ed.; measured between 0 and 20 °C at ~589 nm"). Real, non-dispersive.
const DIELECTRIC_IORS: &[(&str, f64)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

/// Real IOR of a named dielectric (Mitsuba 3's `int_ior`/`ext_ior` names; like Mitsuba, the name
/// is matched case-insensitively), if known.
pub fn named_ior(name: &str) -> Option<f64> {
    let lower = name.trim().to_lowercase();
    DIELECTRIC_IORS
        .iter()
        .find(|(n, _)| *n == lower)
        .map(|&(_, v)| v)
}

/// All dielectric names [`named_ior`] knows, for error messages.
pub fn dielectric_names() -> impl Iterator<Item = &'static str> {
    DIELECTRIC_IORS.iter().map(|(n, _)| *n)
}

/// One measured conductor: rows of (wavelength in µm, η, κ).
struct Conductor {
    name: &'static str,
    rows: &'static [(f64, f64, f64)],
}

/// Gold, P. B. Johnson & R. W. Christy, "Optical constants of the noble metals", Phys. Rev. B 6,
/// 4370 (1972), room temperature; rows 0.3542–0.8920 µm as tabulated in the refractiveindex.info
/// database (`data-nk/main/Au/Johnson.yml`, CC0).
const AU_JOHNSON_CHRISTY_1972: &[(f64, f64, f64)] = &[
    (0.3542, 1.50, 1.866),
    (0.3679, 1.48, 1.895),
    (0.3815, 1.46, 1.933),
    (0.3974, 1.47, 1.952),
    (0.4133, 1.46, 1.958),
    (0.4305, 1.45, 1.948),
    (0.4509, 1.38, 1.914),
    (0.4714, 1.31, 1.849),
    (0.4959, 1.04, 1.833),
    (0.5209, 0.62, 2.081),
    (0.5486, 0.43, 2.455),
    (0.5821, 0.29, 2.863),
    (0.6168, 0.21, 3.272),
    (0.6595, 0.14, 3.697),
    (0.7045, 0.13, 4.103),
    (0.7560, 0.14, 4.542),
    (0.8211, 0.16, 5.083),
    (0.8920, 0.17, 5.663),
];

/// Silver, Johnson & Christy 1972 (as [`AU_JOHNSON_CHRISTY_1972`]; `Ag/Johnson.yml`).
const AG_JOHNSON_CHRISTY_1972: &[(f64, f64, f64)] = &[
    (0.3542, 0.10, 1.419),
    (0.3679, 0.07, 1.657),
    (0.3815, 0.05, 1.864),
    (0.3974, 0.05, 2.070),
    (0.4133, 0.05, 2.275),
    (0.4305, 0.04, 2.462),
    (0.4509, 0.04, 2.657),
    (0.4714, 0.05, 2.869),
    (0.4959, 0.05, 3.093),
    (0.5209, 0.05, 3.324),
    (0.5486, 0.06, 3.586),
    (0.5821, 0.05, 3.858),
    (0.6168, 0.06, 4.152),
    (0.6595, 0.05, 4.483),
    (0.7045, 0.04, 4.838),
    (0.7560, 0.03, 5.242),
    (0.8211, 0.04, 5.727),
    (0.8920, 0.04, 6.312),
];

/// Copper, Johnson & Christy 1972 (as [`AU_JOHNSON_CHRISTY_1972`]; `Cu/Johnson.yml`).
const CU_JOHNSON_CHRISTY_1972: &[(f64, f64, f64)] = &[
    (0.3542, 1.37, 1.916),
    (0.3679, 1.36, 1.975),
    (0.3815, 1.33, 2.045),
    (0.3974, 1.32, 2.116),
    (0.4133, 1.28, 2.207),
    (0.4305, 1.25, 2.305),
    (0.4509, 1.24, 2.397),
    (0.4714, 1.25, 2.483),
    (0.4959, 1.22, 2.564),
    (0.5209, 1.18, 2.608),
    (0.5486, 1.02, 2.577),
    (0.5821, 0.70, 2.704),
    (0.6168, 0.30, 3.205),
    (0.6595, 0.22, 3.747),
    (0.7045, 0.21, 4.205),
    (0.7560, 0.24, 4.665),
    (0.8211, 0.26, 5.180),
    (0.8920, 0.30, 5.768),
];

/// Aluminium, A. D. Rakić, "Algorithm for the determination of intrinsic optical constants of
/// metal films: application to aluminum", Appl. Opt. 34, 4755 (1995); rows 0.32628–0.88561 µm
/// as tabulated in the refractiveindex.info database (`data-nk/main/Al/Rakic.yml`, CC0).
const AL_RAKIC_1995: &[(f64, f64, f64)] = &[
    (0.32628, 0.31474, 3.9165),
    (0.36466, 0.39877, 4.3957),
    (0.41328, 0.52135, 5.0008),
    (0.44280, 0.60790, 5.3676),
    (0.47687, 0.72780, 5.7781),
    (0.51660, 0.87340, 6.2418),
    (0.56357, 1.0728, 6.7839),
    (0.61993, 1.3660, 7.4052),
    (0.65225, 1.5724, 7.7354),
    (0.68881, 1.8301, 8.0601),
    (0.72932, 2.1606, 8.3565),
    (0.77491, 2.6154, 8.4914),
    (0.79478, 2.7675, 8.3866),
    (0.81569, 2.7668, 8.2573),
    (0.83774, 2.6945, 8.1878),
    (0.88561, 2.2802, 8.1134),
];

/// Chromium, P. B. Johnson & R. W. Christy, "Optical constants of transition metals: Ti, V, Cr,
/// Mn, Fe, Co, Ni, and Pd", Phys. Rev. B 9, 5056 (1974); rows 0.354–0.892 µm as tabulated in the
/// refractiveindex.info database (`data-nk/main/Cr/Johnson.yml`, CC0).
#[allow(clippy::approx_constant)] // κ = 3.14 at 0.451 µm is a measurement, not π.
const CR_JOHNSON_CHRISTY_1974: &[(f64, f64, f64)] = &[
    (0.354, 1.84, 2.64),
    (0.368, 1.87, 2.69),
    (0.381, 1.92, 2.74),
    (0.397, 2.00, 2.83),
    (0.413, 2.08, 2.93),
    (0.431, 2.19, 3.04),
    (0.451, 2.33, 3.14),
    (0.471, 2.51, 3.24),
    (0.496, 2.75, 3.30),
    (0.521, 2.94, 3.33),
    (0.549, 3.18, 3.33),
    (0.582, 3.22, 3.30),
    (0.617, 3.17, 3.30),
    (0.659, 3.09, 3.34),
    (0.704, 3.05, 3.39),
    (0.756, 3.08, 3.42),
    (0.821, 3.20, 3.48),
    (0.892, 3.30, 3.52),
];

/// Mitsuba 3 conductor names (chemical symbols, case-sensitive as Mitsuba's file names are).
const CONDUCTORS: &[Conductor] = &[
    Conductor {
        name: "Au",
        rows: AU_JOHNSON_CHRISTY_1972,
    },
    Conductor {
        name: "Ag",
        rows: AG_JOHNSON_CHRISTY_1972,
    },
    Conductor {
        name: "Cu",
        rows: CU_JOHNSON_CHRISTY_1972,
    },
    Conductor {
        name: "Al",
        rows: AL_RAKIC_1995,
    },
    Conductor {
        name: "Cr",
        rows: CR_JOHNSON_CHRISTY_1974,
    },
];

/// Micrometres → metres.
const UM: f64 = 1e-6;

/// (η, κ) spectra of a named conductor (Mitsuba 3's `material` names), if known.
///
/// The measured tables cover about 350–890 nm; outside they hold their end values
/// ([`Spectrum::Tabulated`]), a constant extrapolation, not physics, for UV, IR and radio use.
/// `"none"` is Mitsuba 3's default (`src/bsdfs/conductor.cpp`: material "none", eta/k 0/1): η = 0, κ = 1, i.e. a complex IOR of i, for which the
/// conductor Fresnel reflectance |(cos θ − i)/(cos θ + i)|² is 1 at every angle: a perfect mirror.
pub fn named_conductor(name: &str) -> Option<(Spectrum, Spectrum)> {
    if name == "none" {
        return Some((Spectrum::Uniform(0.0), Spectrum::Uniform(1.0)));
    }
    let c = CONDUCTORS.iter().find(|c| c.name == name)?;
    let wavelengths: Vec<f64> = c.rows.iter().map(|r| r.0 * UM).collect();
    let eta = c.rows.iter().map(|r| r.1).collect();
    let kappa = c.rows.iter().map(|r| r.2).collect();
    Some((
        Spectrum::Tabulated {
            wavelengths: wavelengths.clone(),
            values: eta,
        },
        Spectrum::Tabulated {
            wavelengths,
            values: kappa,
        },
    ))
}

/// All conductor names [`named_conductor`] knows, for error messages.
pub fn conductor_names() -> impl Iterator<Item = &'static str> {
    std::iter::once("none").chain(CONDUCTORS.iter().map(|c| c.name))
}
