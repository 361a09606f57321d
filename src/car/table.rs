//! The car's table (`wishbone car`, docs/car.md): rows `quantity, axle, lateral_g, value, unit` in
//! the catalogue's order (each quantity front then rear, or car), then the cornering states in the
//! order of the lateral accelerations. Written as CSV, JSON or Parquet like the other tables, at
//! full precision; an undefined value is an empty cell / null.
//!
//! Its last column is text, after the numbers, which the sweeps' [`Table`](crate::sweep::Table)
//! does not have: the table is a few dozen rows, so it is written here, whole.

use super::quantity::{Quantity, Scope};
use super::solve::{AxleState, CarValues};
use crate::columns::Axle;
use crate::format::format_number;
use crate::math::Real;
use crate::sweep::csv_field;
use std::io::{self, Write};

/// The table's columns.
pub const CAR_COLUMNS: [&str; 5] = ["quantity", "axle", "lateral_g", "value", "unit"];

/// One row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarRow {
    pub quantity: Quantity,
    /// `front`, `rear` or `car`.
    pub axle: &'static str,
    /// The cornering state's lateral acceleration, g; `None` for a static quantity.
    pub lateral_g: Option<Real>,
    pub value: Option<Real>,
}

impl CarRow {
    /// The axle, when the row is an axle's.
    pub fn axle(&self) -> Option<Axle> {
        match self.axle {
            "front" => Some(Axle::Front),
            "rear" => Some(Axle::Rear),
            _ => None,
        }
    }
}

/// A static quantity's value on an axle (`None` for a car quantity or a state).
fn axle_value(v: &CarValues, q: Quantity, axle: Axle) -> Option<Real> {
    let a = v.axle(axle);
    Some(match q {
        Quantity::Track => a.track_mm,
        Quantity::StaticLoad => a.static_load_n,
        Quantity::SprungCornerMass => a.sprung_corner_mass_kg,
        Quantity::MotionRatio => a.motion_ratio,
        Quantity::WheelRate => a.wheel_rate_n_per_mm,
        Quantity::RideRate => a.ride_rate_n_per_mm,
        Quantity::RideFrequency => a.ride_frequency_hz,
        Quantity::RollCenterHeight => a.roll_center_height_mm,
        Quantity::RollStiffnessSprings => a.roll_stiffness_springs_nm_per_deg,
        Quantity::RollStiffnessBar => a.roll_stiffness_bar_nm_per_deg,
        Quantity::RollStiffnessTyres => a.roll_stiffness_tyres_nm_per_deg,
        Quantity::RollStiffness => a.roll_stiffness_nm_per_deg,
        Quantity::LateralLoadTransfer => a.lateral_load_transfer_n_per_g,
        _ => return None,
    })
}

/// A static car quantity's value.
fn car_value(v: &CarValues, q: Quantity) -> Option<Real> {
    Some(match q {
        Quantity::Wheelbase => v.wheelbase_mm,
        Quantity::FrontMassFraction => v.front_mass_fraction,
        Quantity::SprungMass => v.sprung_mass_kg,
        Quantity::SprungCgX => v.sprung_cg_x_mm,
        Quantity::SprungCgZ => v.sprung_cg_z_mm,
        Quantity::GroundZ => v.ground_z_mm,
        Quantity::RollAxisHeight => v.roll_axis_height_mm,
        Quantity::RollMomentArm => v.roll_moment_arm_mm,
        Quantity::RollGradient => v.roll_gradient_deg_per_g,
        Quantity::LltdFront => v.lltd_front_pct,
        _ => return None,
    })
}

/// A cornering state's value on an axle.
fn state_value(s: &AxleState, q: Quantity) -> Option<Real> {
    match q {
        Quantity::AxleRoll => Some(s.roll_deg),
        Quantity::CamberGroundOuter => Some(s.camber_ground_outer_deg),
        Quantity::CamberGroundInner => Some(s.camber_ground_inner_deg),
        Quantity::RollSteer => Some(s.roll_steer_deg),
        Quantity::StateRollCenterHeight => s.roll_center_height_mm,
        Quantity::LoadOuter => Some(s.load_outer_n),
        Quantity::LoadInner => Some(s.load_inner_n),
        Quantity::WheelLift => Some(if s.wheel_lift() { 1.0 } else { 0.0 }),
        _ => None,
    }
}

/// Every row of the car's table.
pub fn rows(v: &CarValues) -> Vec<CarRow> {
    let mut out = Vec::new();
    for q in Quantity::ALL {
        match q.scope() {
            Scope::Car => out.push(CarRow { quantity: q, axle: "car", lateral_g: None, value: car_value(v, q) }),
            Scope::Axle => {
                for axle in [Axle::Front, Axle::Rear] {
                    out.push(CarRow { quantity: q, axle: axle.as_str(), lateral_g: None, value: axle_value(v, q, axle) });
                }
            }
            Scope::StateCar | Scope::StateAxle => {}
        }
    }
    for s in &v.states {
        for q in Quantity::ALL {
            match q.scope() {
                Scope::StateCar => {
                    out.push(CarRow { quantity: q, axle: "car", lateral_g: Some(s.lateral_g), value: Some(s.body_roll_deg) })
                }
                Scope::StateAxle => {
                    for (axle, a) in [(Axle::Front, &s.front), (Axle::Rear, &s.rear)] {
                        out.push(CarRow { quantity: q, axle: axle.as_str(), lateral_g: Some(s.lateral_g), value: state_value(a, q) });
                    }
                }
                Scope::Car | Scope::Axle => {}
            }
        }
    }
    out
}

fn number(v: Option<Real>, s: &mut String, null: &str) {
    match v.filter(|v| v.is_finite()) {
        Some(v) => format_number(v, s),
        None => s.push_str(null),
    }
}

/// CSV: a header line, then one line per row.
pub fn write_csv(rows: &[CarRow], w: &mut dyn Write) -> io::Result<()> {
    let mut s = CAR_COLUMNS.join(",");
    s.push('\n');
    for r in rows {
        csv_field(r.quantity.name(), &mut s);
        s.push(',');
        s.push_str(r.axle);
        s.push(',');
        number(r.lateral_g, &mut s, "");
        s.push(',');
        number(r.value, &mut s, "");
        s.push(',');
        csv_field(r.quantity.unit(), &mut s);
        s.push('\n');
    }
    w.write_all(s.as_bytes())
}

/// JSON: an array of objects, keys in column order.
pub fn write_json(rows: &[CarRow], w: &mut dyn Write) -> io::Result<()> {
    let text = |t: &str| serde_json::Value::from(t).to_string();
    let mut s = String::from("[\n");
    for (i, r) in rows.iter().enumerate() {
        s.push_str(&format!("  {{\"quantity\": {}, \"axle\": {}, \"lateral_g\": ", text(r.quantity.name()), text(r.axle)));
        number(r.lateral_g, &mut s, "null");
        s.push_str(", \"value\": ");
        number(r.value, &mut s, "null");
        s.push_str(&format!(", \"unit\": {}}}", text(r.quantity.unit())));
        s.push_str(if i + 1 == rows.len() { "\n" } else { ",\n" });
    }
    s.push_str("]\n");
    w.write_all(s.as_bytes())
}

/// Parquet: `quantity`, `axle` and `unit` as required UTF-8 strings, `lateral_g` and `value` as
/// optional doubles (null where the CSV cell is empty), one row group, Snappy pages; `metadata`
/// (key, value) in the file's key-value metadata.
pub fn write_parquet(rows: &[CarRow], metadata: &[(&str, String)], w: &mut dyn Write) -> io::Result<()> {
    use parquet::basic::{Compression, LogicalType, Repetition, Type as PhysicalType};
    use parquet::data_type::{ByteArray, ByteArrayType, DoubleType};
    use parquet::file::metadata::KeyValue;
    use parquet::file::properties::WriterProperties;
    use parquet::file::writer::SerializedFileWriter;
    use parquet::schema::types::Type;
    use std::sync::Arc;
    fn err(e: parquet::errors::ParquetError) -> io::Error {
        io::Error::other(e)
    }
    let text_field = |name: &str| {
        Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
            .with_repetition(Repetition::REQUIRED)
            .with_logical_type(Some(LogicalType::String))
            .build()
            .map(Arc::new)
    };
    let double_field =
        |name: &str| Type::primitive_type_builder(name, PhysicalType::DOUBLE).with_repetition(Repetition::OPTIONAL).build().map(Arc::new);
    let fields = vec![
        text_field("quantity").map_err(err)?,
        text_field("axle").map_err(err)?,
        double_field("lateral_g").map_err(err)?,
        double_field("value").map_err(err)?,
        text_field("unit").map_err(err)?,
    ];
    let schema = Arc::new(Type::group_type_builder("wishbone").with_fields(fields).build().map_err(err)?);
    let kv = metadata.iter().map(|(k, v)| KeyValue::new(k.to_string(), v.clone())).collect();
    let props = Arc::new(WriterProperties::builder().set_compression(Compression::SNAPPY).set_key_value_metadata(Some(kv)).build());
    let mut file = SerializedFileWriter::new(Vec::new(), schema, props).map_err(err)?;
    let mut group = file.next_row_group().map_err(err)?;
    let texts: [fn(&CarRow) -> &'static str; 3] = [|r| r.quantity.name(), |r| r.axle, |r| r.quantity.unit()];
    let numbers: [fn(&CarRow) -> Option<Real>; 2] = [|r| r.lateral_g, |r| r.value];
    // Columns in schema order: two texts, two numbers, one text.
    for (k, col) in [(0usize, false), (1, false), (0, true), (1, true), (2, false)] {
        let mut column = group.next_column().map_err(err)?.ok_or_else(|| io::Error::other("parquet: missing column"))?;
        if col {
            let values: Vec<Option<Real>> = rows.iter().map(|r| numbers[k](r).filter(|v| v.is_finite()).map(|v| v + 0.0)).collect();
            let defined: Vec<Real> = values.iter().flatten().copied().collect();
            let levels: Vec<i16> = values.iter().map(|v| i16::from(v.is_some())).collect();
            column.typed::<DoubleType>().write_batch(&defined, Some(&levels), None).map_err(err)?;
        } else {
            let strings: Vec<ByteArray> = rows.iter().map(|r| ByteArray::from(texts[k](r))).collect();
            column.typed::<ByteArrayType>().write_batch(&strings, None, None).map_err(err)?;
        }
        column.close().map_err(err)?;
    }
    group.close().map_err(err)?;
    let bytes = file.into_inner().map_err(err)?;
    w.write_all(&bytes)
}
