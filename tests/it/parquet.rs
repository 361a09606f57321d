//! `--format parquet` (issue 13) for `sweep`, `surface` and `roll`: each file read back by an
//! independent reader (Python's pyarrow, the Arrow C++ reader, where `.ci/run` installed it) and by
//! the parquet crate's own, and compared bit for bit with the CSV of the same command.

use crate::support::{root, skip, stderr, wishbone};
use parquet::basic::{Repetition, Type as PhysicalType};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use std::collections::BTreeMap;
use std::path::Path;

/// A table as read: the column names and, per row, each value (`None`: empty cell / null): a
/// number as its bits in hex, a text column's name (docs/columns.md) as `s:` and the text.
#[derive(Debug, PartialEq)]
struct Read {
    header: Vec<String>,
    rows: Vec<Vec<Option<String>>>,
}

fn bits(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

fn is_text(name: &str) -> bool {
    crate::packaging::TEXT_COLUMNS.contains(&name)
}

fn csv(text: &str) -> Read {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
    let cell = |j: usize, c: &str| {
        if is_text(&header[j]) {
            Some(format!("s:{c}"))
        } else {
            (!c.is_empty()).then(|| bits(c.parse().unwrap()))
        }
    };
    let rows = lines.map(|l| l.split(',').enumerate().map(|(j, c)| cell(j, c)).collect()).collect();
    Read { header, rows }
}

/// The parquet crate's record reader; also checks every column is an optional DOUBLE.
fn read_rust(path: &Path) -> (Read, BTreeMap<String, String>, usize) {
    let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
    let meta = reader.metadata().file_metadata();
    let header = meta.schema_descr().columns().iter().map(|c| c.name().to_string()).collect();
    for c in meta.schema_descr().columns() {
        let (kind, repetition) =
            if is_text(c.name()) { (PhysicalType::BYTE_ARRAY, Repetition::REQUIRED) } else { (PhysicalType::DOUBLE, Repetition::OPTIONAL) };
        assert_eq!(c.physical_type(), kind, "{}", c.name());
        assert_eq!(c.self_type().get_basic_info().repetition(), repetition, "{}", c.name());
    }
    let kv = meta.key_value_metadata().unwrap().iter().map(|k| (k.key.clone(), k.value.clone().unwrap())).collect();
    let rows = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| {
            r.unwrap()
                .get_column_iter()
                .map(|(_, f)| match f {
                    Field::Double(v) => Some(bits(*v)),
                    Field::Str(t) => Some(format!("s:{t}")),
                    Field::Null => None,
                    f => panic!("not a double: {f:?}"),
                })
                .collect()
        })
        .collect();
    (Read { header, rows }, kv, reader.num_row_groups())
}

/// pyarrow's reader: the raw bits of every value (nulls as None) and the key-value metadata;
/// `None` (a visible skip) where pyarrow is not installed.
fn read_pyarrow(path: &Path) -> Option<(Read, BTreeMap<String, String>)> {
    let have = std::process::Command::new("python3").args(["-c", "import pyarrow"]).output();
    if !have.is_ok_and(|o| o.status.success()) {
        skip("Python's pyarrow is not installed (.ci/run installs it: python3 -m pip install pyarrow)");
        return None;
    }
    let script = r#"
import json, sys, struct
import pyarrow.parquet as pq
t = pq.read_table(sys.argv[1])
cols = []
for c in t.columns:
    if str(c.type) == "string":
        cols.append(["s:" + v for v in c.to_pylist()])
        continue
    assert str(c.type) == "double", c.type
    cols.append([None if v is None else "%016x" % struct.unpack("<Q", struct.pack("<d", v))[0] for v in c.to_pylist()])
rows = [list(r) for r in zip(*cols)] if cols else []
meta = {k.decode(): v.decode() for k, v in (t.schema.metadata or {}).items()}
print(json.dumps({"header": t.column_names, "rows": rows, "meta": meta}))
"#;
    let o = std::process::Command::new("python3").args(["-c", script, path.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "pyarrow: {}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let header = v["header"].as_array().unwrap().iter().map(|h| h.as_str().unwrap().to_string()).collect();
    let rows = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|c| c.as_str().map(str::to_string)).collect())
        .collect();
    let meta = v["meta"].as_object().unwrap().iter().map(|(k, v)| (k.clone(), v.as_str().unwrap().to_string())).collect();
    Some((Read { header, rows }, meta))
}

/// Runs `args` once with `-o FILE.csv` and once with `--format parquet -o FILE.parquet`; checks
/// both readers give the CSV's values bit for bit and the metadata names the units and the design.
/// Returns the rows and the row groups.
fn same_as_csv(args: &[&str], design: &str) -> (usize, usize) {
    let t = tempfile::tempdir().unwrap();
    let (c, p) = (t.path().join("t.csv"), t.path().join("t.parquet"));
    let run = |extra: &[&str]| {
        let all: Vec<&str> = args.iter().copied().chain(extra.iter().copied()).collect();
        let o = wishbone(&all);
        assert_eq!(o.status.code(), Some(0), "{all:?}: {}", stderr(&o));
    };
    run(&["-o", c.to_str().unwrap()]);
    run(&["--format", "parquet", "-o", p.to_str().unwrap()]);
    let want = csv(&std::fs::read_to_string(&c).unwrap());
    let (got, kv, groups) = read_rust(&p);
    assert_eq!(got.header, want.header, "{args:?}");
    assert!(got.rows == want.rows, "{args:?}: the parquet crate reads other values than the CSV's");
    let (d, _) = wishbone::load(&root().join(design)).unwrap();
    // A text column (a name) has no unit: "".
    let units: Vec<String> =
        want.header.iter().map(|h| format!("\"{h}\":\"{}\"", if is_text(h) { "" } else { wishbone::sweep::unit_of(h) })).collect();
    let expected = BTreeMap::from([
        ("wishbone.units".to_string(), format!("{{{}}}", units.join(","))),
        ("wishbone.design.name".to_string(), d.name.clone()),
        ("wishbone.design.sha256".to_string(), d.content_hash()),
    ]);
    assert_eq!(kv, expected, "{args:?}");
    if let Some((py, meta)) = read_pyarrow(&p) {
        assert_eq!(py.header, want.header, "{args:?}");
        assert!(py.rows == want.rows, "{args:?}: pyarrow reads other values than the CSV's");
        assert_eq!(meta, expected, "{args:?}");
    }
    (want.rows.len(), groups)
}

#[test]
fn surface_parquet_reads_back_as_its_csv() {
    let (rows, _) =
        same_as_csv(&["surface", "designs/fsae-front.yaml", "--lambda", "-10:10:7", "--rack", "-20:20:5"], "designs/fsae-front.yaml");
    assert_eq!(rows, 35);
    // More rows than a row group (2¹⁷), so the file has two and the second is short.
    let (rows, groups) = same_as_csv(&["surface", "designs/fsae-rear.yaml", "--lambda", "-5:5:140000"], "designs/fsae-rear.yaml");
    assert_eq!((rows, groups), (140_000, 2));
}

#[test]
fn sweep_parquet_reads_back_as_its_csv() {
    for (design, extra) in [("fsae-front", &["--rack", "-20,0,20"][..]), ("road-front", &[][..]), ("fsae-rear", &[][..])] {
        let path = format!("designs/{design}.yaml");
        let args: Vec<&str> = ["sweep", path.as_str(), "--travel", "-25:25:11"].into_iter().chain(extra.iter().copied()).collect();
        let (rows, _) = same_as_csv(&args, &path);
        assert_eq!(rows, 11 * if extra.is_empty() { 1 } else { 3 });
    }
}

#[test]
fn roll_parquet_reads_back_as_its_csv_with_nulls() {
    same_as_csv(&["roll", "designs/fsae-front.yaml", "--roll", "-2:2:5", "--rack", "-10,10"], "designs/fsae-front.yaml");
    // Parallel arms: the roll centre is undefined (empty in the CSV), null in Parquet.
    let t = tempfile::tempdir().unwrap();
    let p = t.path().join("r.parquet");
    let o = wishbone(&["roll", "tests/data/parallel-arms.yaml", "--roll", "-1:1:3", "--format", "parquet", "-o", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (r, _, _) = read_rust(&p);
    let j = r.header.iter().position(|h| h == "roll_center_y_mm").unwrap();
    assert!(r.rows.iter().all(|row| row[j].is_none()), "{:?}", r.rows);
    same_as_csv(&["roll", "tests/data/parallel-arms.yaml", "--roll", "-1:1:3"], "tests/data/parallel-arms.yaml");
}

#[test]
fn parquet_is_the_same_bytes_every_time() {
    let t = tempfile::tempdir().unwrap();
    let files: Vec<Vec<u8>> = (0..2)
        .map(|i| {
            let p = t.path().join(format!("{i}.parquet"));
            let o = wishbone(&[
                "surface",
                "designs/road-front.yaml",
                "--lambda",
                "-8:8:301",
                "--rack",
                "-20:20:41",
                "--format",
                "parquet",
                "-o",
                p.to_str().unwrap(),
            ]);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            std::fs::read(p).unwrap()
        })
        .collect();
    assert!(files[0] == files[1], "two runs gave different files");
    assert_eq!(&files[0][..4], b"PAR1");
}

#[test]
fn parquet_needs_a_file_and_only_tables_of_numbers_offer_it() {
    for cmd in ["sweep", "roll"] {
        let o = wishbone(&[cmd, "designs/fsae-front.yaml", "--format", "parquet"]);
        assert_eq!(o.status.code(), Some(2), "{cmd}");
        assert!(stderr(&o).contains("--format parquet needs -o FILE"), "{cmd}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{cmd}: wrote to stdout");
    }
    let o = wishbone(&["surface", "designs/fsae-front.yaml", "--lambda", "0", "--format", "parquet"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--format parquet needs -o FILE"), "{}", stderr(&o));
    // Sensitivity has text columns: no parquet there.
    let o = wishbone(&["sensitivity", "designs/fsae-front.yaml", "--format", "parquet", "-o", "/tmp/never.parquet"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("invalid value 'parquet'"), "{}", stderr(&o));
}
