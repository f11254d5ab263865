//! A load case: a flight flown with its reference flights, decomposed and summarized.

use crate::analysis::Decomposition;
use crate::analysis::FlightSummary;
use crate::analysis::LayerOptions;
use crate::analysis::TrustCriteria;
use crate::flight::{FlightError, FlightOptions, Response, Trajectory};
use crate::linear::MarginCriteria;
use crate::vehicle::Vehicle;
use crate::wind::WindProfile;

/// Which flight of a study: the flight asked for, or one of its references.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The flight asked for (flexible unless its options say otherwise).
    Flight,
    /// The rigid comparison: the same flight with the elastic and slosh freedoms frozen.
    Rigid,
    /// The static-aeroelastic reference: the elastic freedoms held in static equilibrium.
    StaticElastic,
}

/// Why a study failed: one of its flights, or the decomposition of the load.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StudyError {
    /// A flight could not be completed.
    #[error("{error}")]
    Flight {
        /// Which flight.
        role: Role,
        /// Why.
        error: FlightError,
    },
    /// The flights could not be decomposed ([`crate::analysis::decompose`]).
    #[error("{0}")]
    Decomposition(String),
}

impl From<StudyError> for FlightError {
    /// The flight's own error; a failed decomposition as [`FlightError::Options`].
    fn from(e: StudyError) -> FlightError {
        match e {
            StudyError::Flight { error, .. } => error,
            StudyError::Decomposition(m) => FlightError::Options(m),
        }
    }
}

/// What a study flies and how it is summarized.
#[derive(Debug, Clone)]
pub struct StudyOptions {
    /// Options of the flight asked for.
    pub flight: FlightOptions,
    /// Also fly the rigid comparison and the static-aeroelastic reference, and decompose
    /// the load.
    pub references: bool,
    /// The bounds of the trust warnings.
    pub trust: TrustCriteria,
    /// How the shear layers are inspected; None: no inspection (nor in calm air).
    pub layers: Option<LayerOptions>,
    /// The criteria the attitude loop is judged by along the flight, every
    /// [`CONTROL_MARGIN_INTERVAL_S`]; None: not judged.
    pub control_margins: Option<MarginCriteria>,
}

/// The interval of the control-margin check of a study (s).
pub const CONTROL_MARGIN_INTERVAL_S: f64 = 10.0;

impl StudyOptions {
    /// A study of a flight flown with `flight`, with its references when `references`,
    /// the default trust criteria and no layer inspection.
    pub fn new(flight: FlightOptions, references: bool) -> StudyOptions {
        StudyOptions {
            flight,
            references,
            trust: TrustCriteria::default(),
            layers: None,
            control_margins: None,
        }
    }
}

/// The reference flights of a flight, and the decomposition of its load they give.
#[derive(Debug, Clone)]
pub struct References {
    /// The rigid comparison.
    pub rigid: Trajectory,
    /// The static-aeroelastic reference.
    pub static_elastic: Trajectory,
    /// The flight's load decomposed into rigid, static-aeroelastic and dynamic parts
    /// ([`crate::analysis::decompose`]).
    pub decomposition: Decomposition,
    /// Flown in both planes, the yaw plane's load decomposed the same way (of the three
    /// flights' [`Trajectory::yaw_view`]s); None in the pitch plane alone.
    pub yaw_decomposition: Option<Decomposition>,
}

/// A flown and summarized study.
#[derive(Debug, Clone)]
pub struct Study {
    /// The flight asked for.
    pub flight: Trajectory,
    /// Its reference flights, when asked for.
    pub references: Option<References>,
    /// The summary, with the rigid comparison's peak, the trust warnings and the layer
    /// inspection filled in.
    pub summary: FlightSummary,
}

impl Study {
    /// The rigid comparison, when flown.
    pub fn rigid(&self) -> Option<&Trajectory> {
        self.references.as_ref().map(|r| &r.rigid)
    }

    /// The static-aeroelastic reference, when flown.
    pub fn static_elastic(&self) -> Option<&Trajectory> {
        self.references.as_ref().map(|r| &r.static_elastic)
    }

    /// The decomposition of the flight's load, when the references were flown.
    pub fn decomposition(&self) -> Option<&Decomposition> {
        self.references.as_ref().map(|r| &r.decomposition)
    }

    /// Flown in both planes, the yaw plane's decomposition of its load ([`References`]),
    /// when the references were flown.
    pub fn yaw_decomposition(&self) -> Option<&Decomposition> {
        self.references
            .as_ref()
            .and_then(|r| r.yaw_decomposition.as_ref())
    }
}

/// The flight options of the static-aeroelastic reference of a flight flown with `o`: the
/// same with the elastic freedoms held in static equilibrium.
pub fn static_elastic_options(o: &FlightOptions) -> FlightOptions {
    let mut s = o.clone();
    s.model.response = s.model.response.static_elastic_reference();
    s
}

/// The flight options of the rigid comparison of a flight flown with `o`.
pub fn rigid_options(o: &FlightOptions) -> FlightOptions {
    let mut r = o.clone();
    r.model.response = Response::Rigid;
    r
}

/// Flies `vehicle` through `profile` (None: calm air) with `options` and, when
/// `references`, its rigid comparison and its static-aeroelastic reference, with the
/// decomposition of the load. The three flights are independent and fly in
/// parallel (rayon); a failure is reported as the sequence flight, rigid, reference would
/// meet it.
pub fn fly_with_references(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    references: bool,
) -> Result<(Trajectory, Option<References>), StudyError> {
    let (flight, references, _) =
        fly_with_references_and_views(vehicle, profile, options, references)?;
    Ok((flight, references))
}

/// The yaw-plane views ([`Trajectory::yaw_view`]) of a flight in both planes and of its
/// references, each taken once (a view copies every sample).
#[derive(Default)]
struct YawViews {
    flight: Option<Trajectory>,
    static_elastic: Option<Trajectory>,
    rigid: Option<Trajectory>,
}

/// [`fly_with_references`], with the yaw-plane views its decomposition took (none without
/// references or in the pitch plane alone).
fn fly_with_references_and_views(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    references: bool,
) -> Result<(Trajectory, Option<References>, YawViews), StudyError> {
    let fly_reference =
        |o: FlightOptions, role| references.then(|| fly_as(vehicle, profile, &o, role));
    // with the references, the flexible flight solves the static equilibrium on its own
    // state too: the one-trajectory decomposition's reference
    let flight_options = FlightOptions {
        static_on_trajectory: options.static_on_trajectory || references,
        ..options.clone()
    };
    let ((flight, rigid), static_elastic) = rayon::join(
        || {
            rayon::join(
                || fly_as(vehicle, profile, &flight_options, Role::Flight),
                || fly_reference(rigid_options(options), Role::Rigid),
            )
        },
        || fly_reference(static_elastic_options(options), Role::StaticElastic),
    );
    let flight = flight?;
    let mut views = YawViews::default();
    let references = match (rigid, static_elastic) {
        (Some(rigid), Some(static_elastic)) => {
            let (rigid, static_elastic) = (rigid?, static_elastic?);
            let decomposition = crate::analysis::decompose(&flight, &static_elastic, &rigid)
                .map_err(StudyError::Decomposition)?;
            views = YawViews {
                flight: flight.yaw_view(),
                static_elastic: static_elastic.yaw_view(),
                rigid: rigid.yaw_view(),
            };
            let yaw_decomposition = match (&views.flight, &views.static_elastic, &views.rigid) {
                (Some(f), Some(s), Some(r)) => {
                    Some(crate::analysis::decompose(f, s, r).map_err(StudyError::Decomposition)?)
                }
                _ => None,
            };
            Some(References {
                rigid,
                static_elastic,
                decomposition,
                yaw_decomposition,
            })
        }
        _ => None,
    };
    Ok((flight, references, views))
}

fn fly_as(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
    role: Role,
) -> Result<Trajectory, StudyError> {
    crate::flight::fly(vehicle, profile, options)
        .map_err(|error| StudyError::Flight { role, error })
}

/// Flies the study `o` of `vehicle` through `profile` (None: calm air) and summarizes it:
/// the peaks (with the rigid comparison's), the trust warnings and, with `o.layers` and a
/// profile, the shear layers and the response to each.
pub fn study(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    o: &StudyOptions,
) -> Result<Study, StudyError> {
    let margins = |c: &MarginCriteria| {
        crate::linear::check_flight(vehicle, profile, &o.flight, CONTROL_MARGIN_INTERVAL_S, c)
            .map_err(|error| StudyError::Flight {
                role: Role::Flight,
                error,
            })
    };
    let (flown, control_margins) = rayon::join(
        || fly_with_references_and_views(vehicle, profile, &o.flight, o.references),
        || o.control_margins.as_ref().map(margins),
    );
    let (flight, references, mut views) = flown?;
    // the yaw plane's layers read its view (the warnings read both planes themselves)
    if views.flight.is_none() && o.layers.is_some() && profile.is_some() {
        views.flight = flight.yaw_view();
    }
    let rigid = references.as_ref().map(|r| &r.rigid);
    let decomposition = references.as_ref().map(|r| &r.decomposition);
    let mut summary = crate::analysis::summarize(&flight, rigid, decomposition);
    summary.warnings = crate::analysis::assess(vehicle, &flight, &o.trust);
    if let (Some(tp), Some(r)) = (summary.two_plane.as_mut(), references.as_ref()) {
        tp.yaw_decomposition = r.yaw_decomposition.clone();
    }
    // flown in both planes the layers are the wind vector's shears
    let layer_options = o.layers.clone().map(|mut l| {
        l.vector_shear |= summary.two_plane.is_some();
        l
    });
    summary.layers = match (profile, &layer_options) {
        (Some(p), Some(layers)) => Some(crate::analysis::inspect(
            p,
            &flight,
            references.as_ref().map(|r| &r.static_elastic),
            rigid,
            decomposition,
            layers,
        )),
        _ => None,
    };
    if let (Some(tp), Some(p), Some(layers), Some(yaw)) = (
        summary.two_plane.as_mut(),
        profile,
        &layer_options,
        &views.flight,
    ) {
        tp.yaw_layers = Some(crate::analysis::inspect(
            p,
            yaw,
            views.static_elastic.as_ref(),
            views.rigid.as_ref(),
            references
                .as_ref()
                .and_then(|r| r.yaw_decomposition.as_ref()),
            layers,
        ));
    }
    summary.control_margins = control_margins.transpose()?;
    summary.structural_margins = crate::analysis::structural_margins(vehicle, &flight, None);
    Ok(Study {
        flight,
        references,
        summary,
    })
}

/// Flies `vehicle` through `profile` with `options` (flexible) with its rigid comparison
/// and its static-aeroelastic reference ([`fly_with_references`]): the flight and its
/// references, the decomposition of its load among them.
pub fn fly_decomposed(
    vehicle: &Vehicle,
    profile: Option<&WindProfile>,
    options: &FlightOptions,
) -> Result<(Trajectory, References), FlightError> {
    let (f, r) = fly_with_references(vehicle, profile, options, true)?;
    Ok((f, r.expect("references were asked for")))
}
