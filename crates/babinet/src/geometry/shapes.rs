//! Tessellation of Mitsuba's analytic shapes (rectangle, cube, sphere, disk) in their local frames.
