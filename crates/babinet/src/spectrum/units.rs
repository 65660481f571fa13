//! Parsing of quantities with units: wavelengths ("500nm", "0.5um", "10cm") or frequencies
//! ("3.5GHz") converted to a wavelength in metres.
