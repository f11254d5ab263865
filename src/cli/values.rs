//! The values of the enumerated options as clap lists them in `--help`, each mapped onto
//! the library's own type: clap stays in the binary, and the library's enums derive no
//! command-line trait.

use clap::builder::{EnumValueParser, TypedValueParser};
use lvwind::environment::AtmosphereModel;
use lvwind::flight::AboveProfileTop;
use lvwind::study::ensemble::Pairing;
use lvwind::units::UnitSystem;
use lvwind::wind::io::SoundingFormat;

/// `--units`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Units {
    /// SI: m, kg, s, N, Pa, N m.
    Si,
    /// The seed paper's units: ft, slug, lb, ft/s, psf, ft-lb.
    Us,
}

impl From<Units> for UnitSystem {
    fn from(u: Units) -> UnitSystem {
        match u {
            Units::Si => UnitSystem::Si,
            Units::Us => UnitSystem::Us,
        }
    }
}

/// `--pairing`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum PairingArg {
    /// Every dispersed vehicle against every profile.
    Cross,
    /// Dispersed vehicle j with the j-th profile of the sorted list.
    OneToOne,
}

impl From<PairingArg> for Pairing {
    fn from(p: PairingArg) -> Pairing {
        match p {
            PairingArg::Cross => Pairing::Cross,
            PairingArg::OneToOne => Pairing::OneToOne,
        }
    }
}

/// The parser of `--pairing`, giving the library's [`Pairing`].
pub fn pairing() -> impl TypedValueParser<Value = Pairing> {
    EnumValueParser::<PairingArg>::new().map(Pairing::from)
}

/// `--atmosphere`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Atmosphere {
    /// The US Standard Atmosphere 1976 with the pad at sea level.
    Standard,
    /// The sounding's measured pressure and temperature (and humidity), blended into US76
    /// above its top; needs a profile that has them.
    Sounding,
}

impl From<Atmosphere> for AtmosphereModel {
    fn from(a: Atmosphere) -> AtmosphereModel {
        match a {
            Atmosphere::Standard => AtmosphereModel::Standard,
            Atmosphere::Sounding => AtmosphereModel::Sounding,
        }
    }
}

/// `--above-top`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum AboveTop {
    /// The flight ends at the top of the measured data (the seed paper's practice).
    End,
    /// The last measured wind holds above the top; the flight goes on.
    Hold,
}

impl From<AboveTop> for AboveProfileTop {
    fn from(a: AboveTop) -> AboveProfileTop {
        match a {
            AboveTop::End => AboveProfileTop::End,
            AboveTop::Hold => AboveProfileTop::Hold,
        }
    }
}

/// `--format`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// lvwind's own CSV profile file.
    Csv,
    /// University of Wyoming upper-air sounding, TEXT:LIST.
    Wyoming,
    /// ARM `sondewnpn` radiosonde datastream, netCDF-3.
    Arm,
}

impl From<Format> for SoundingFormat {
    fn from(f: Format) -> SoundingFormat {
        match f {
            Format::Csv => SoundingFormat::Csv,
            Format::Wyoming => SoundingFormat::Wyoming,
            Format::Arm => SoundingFormat::Arm,
        }
    }
}

/// The parser of `--units`, giving the library's [`UnitSystem`].
pub fn units() -> impl TypedValueParser<Value = UnitSystem> {
    EnumValueParser::<Units>::new().map(UnitSystem::from)
}

/// The parser of `--atmosphere`, giving the library's [`AtmosphereModel`].
pub fn atmosphere() -> impl TypedValueParser<Value = AtmosphereModel> {
    EnumValueParser::<Atmosphere>::new().map(AtmosphereModel::from)
}

/// The parser of `--above-top`, giving the library's [`AboveProfileTop`].
pub fn above_top() -> impl TypedValueParser<Value = AboveProfileTop> {
    EnumValueParser::<AboveTop>::new().map(AboveProfileTop::from)
}

/// The parser of `--format`, giving the library's [`SoundingFormat`].
pub fn format() -> impl TypedValueParser<Value = SoundingFormat> {
    EnumValueParser::<Format>::new().map(SoundingFormat::from)
}
