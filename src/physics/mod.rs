//! The physical world the criterion is applied to: a table of real fluids
//! with their sources, the note's discretisation constants, and the
//! time-step criteria published for surface tension, so that the note's
//! bound can be set beside them.
//!
//! Everything here is plain data and pure functions in SI units (m, s, kg,
//! N/m, Pa·s); nothing reads files.

mod fluids;
mod published;
mod scheme;

pub use fluids::{fluid, Fluid, Span, FLUIDS};
pub use published::{
    basilisk, brackbill, brackbill_free_surface, denner_evrard_van_wachem_2022,
    denner_van_wachem_2015, galusinski_vigneaux, morris_2000, note_as_galusinski_vigneaux,
    Criterion, GvConstants, DEVW2022_CAPILLARY_WAVE, GV_PRACTICE,
};
pub use scheme::Scheme;
