//! Mitsuba 3 XML scene loading.
