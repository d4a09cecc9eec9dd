//! The visual grammar shared by every figure: a line style per model, a
//! colour per quantity or case (Okabe–Ito, safe for the common forms of
//! colour blindness), one style for reference lines, one marker for stops.
//! [`grammar_markdown`] states it once, for `report.md`.

/// An RGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Okabe–Ito blue.
    pub const BLUE: Rgb = Rgb(0, 114, 178);
    /// Okabe–Ito orange.
    pub const ORANGE: Rgb = Rgb(230, 159, 0);
    /// Okabe–Ito bluish green.
    pub const GREEN: Rgb = Rgb(0, 158, 115);
    /// Okabe–Ito vermillion.
    pub const RED: Rgb = Rgb(213, 94, 0);
    /// Okabe–Ito reddish purple.
    pub const PURPLE: Rgb = Rgb(204, 121, 167);
    /// Okabe–Ito sky blue.
    pub const SKY: Rgb = Rgb(86, 180, 233);
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
    /// Grey: reference lines and closed forms.
    pub const GREY: Rgb = Rgb(110, 110, 110);

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }

    /// The colour's name, for captions ("blue", "vermillion", ...).
    pub fn name(self) -> &'static str {
        match self {
            Rgb::BLUE => "blue",
            Rgb::ORANGE => "orange",
            Rgb::GREEN => "green",
            Rgb::RED => "vermillion",
            Rgb::PURPLE => "purple",
            Rgb::SKY => "sky blue",
            Rgb::BLACK => "black",
            Rgb::GREY => "grey",
            _ => "custom",
        }
    }
}

/// Which model drew a curve: its line style.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// Eq. (tdirect), the paper's equations: solid.
    Asymptotic,
    /// The order-reduced form of (tdirect): dashed.
    OrderReduced,
    /// The rigid wall (kappa = 0): dotted.
    Rigid,
    /// The full thin-film model: dash-dot.
    Full,
    /// A closed form evaluated along a run (e.g. Delta_eq(X_G'(T))): thin
    /// grey dashed, like the reference lines.
    ClosedForm,
    /// Not a model: data such as a pressure profile or a bisection result
    /// (solid).
    Data,
}

impl Model {
    /// Name in the data CSV's `model` column.
    pub fn name(self) -> &'static str {
        match self {
            Model::Asymptotic => "asymptotic",
            Model::OrderReduced => "order-reduced",
            Model::Rigid => "rigid",
            Model::Full => "full",
            Model::ClosedForm => "closed-form",
            Model::Data => "data",
        }
    }

    /// From softlub's model kind.
    pub fn of(kind: softlub::solve::ModelKind) -> Model {
        use softlub::solve::ModelKind as K;
        match kind {
            K::Asymptotic => Model::Asymptotic,
            K::OrderReduced => Model::OrderReduced,
            K::Rigid => Model::Rigid,
            _ => Model::Full,
        }
    }

    /// SVG `stroke-dasharray` in points (`None`: solid).
    pub fn dash(self) -> Option<&'static str> {
        match self {
            Model::Asymptotic | Model::Data => None,
            Model::OrderReduced => Some("5.5 2.8"),
            Model::Rigid => Some("0.1 2.6"),
            Model::Full => Some("7 2.2 1.2 2.2"),
            Model::ClosedForm => Some(REF_DASH),
        }
    }

    /// Stroke width in points.
    pub fn width(self) -> f64 {
        match self {
            Model::Rigid => 1.9,
            Model::ClosedForm => REF_WIDTH,
            _ => 1.4,
        }
    }
}

/// Reference lines (closed-form heights and speeds): colour.
pub const REF_COLOR: Rgb = Rgb::GREY;
/// Reference lines: width in points.
pub const REF_WIDTH: f64 = 0.8;
/// Reference lines: dash pattern.
pub const REF_DASH: &str = "3 2";

/// The grammar in words, for the report.
pub fn grammar_markdown() -> String {
    "**How to read the figures.** One line style per model: Eq. (tdirect) (asymptotic) solid, \
     order-reduced dashed, rigid wall dotted, full thin-film model dash-dot. \
     One colour per case or quantity (Okabe–Ito palette, readable with the common colour-vision deficiencies); \
     the legend under each panel names them. Closed forms — reference lines such as the singular height Δc1, \
     Δ∞ (ssh), U∞ (ssv), U_c (tresh), and curves such as Δ_eq(X_G′(T)) — are thin grey dashed lines, \
     labelled in the margin beside the panel. A filled circle with a black rim ends a curve that stopped \
     (singularity, contact, blow-up); the legend says which stop. A run that stops within the first quarter \
     of a longer run's time axis gets a second row of panels zoomed onto it, titled with their end time \
     (Fig. 7); the legend above explains them. Each figure's data is in `figN.csv` \
     (columns figure, panel, series, model, t, value) and its caption in `figN.json`.\n"
        .to_string()
}
