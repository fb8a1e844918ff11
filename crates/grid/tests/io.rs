//! Save/load round trips, bad input as typed errors naming the file, atomic writes, ROS export.

use std::path::{Path, PathBuf};

use cogrid_dst_core::{FocalSet, MapSet, Mass};
use cogrid_grid::io::{self, npy, ros, sidecar::sidecar_path};
use cogrid_grid::{CategoricalGrid, GridError, GridGeometry, MapGrid, MassGrid, Raster};
use proptest::prelude::*;

fn tmpdir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("cogrid-grid-{tag}-"))
        .tempdir()
        .unwrap()
}

fn sample_cat(w: usize, h: usize) -> CategoricalGrid {
    let g = GridGeometry::new(-3.5, 12.0, 0.5, w, h).unwrap();
    Raster::from_vec(
        g,
        (0..w * h)
            .map(|i| FocalSet::from_bits_retain((i * 5 % 16) as u8))
            .collect(),
    )
    .unwrap()
}

fn sample_dense(w: usize, h: usize) -> MassGrid {
    let g = GridGeometry::new(100.0, -40.0, 0.25, w, h).unwrap();
    Raster::from_vec(
        g,
        (0..w * h)
            .map(|i| {
                Mass::from_pairs([
                    (FocalSet::from_bits_retain((i % 15) as u8), 0.25),
                    (FocalSet::O, 0.5),
                    (FocalSet::THETA, 0.25),
                ])
                .unwrap()
            })
            .collect(),
    )
    .unwrap()
}

fn names_file(e: &GridError, p: &Path) -> bool {
    match e {
        GridError::BadFile { path, .. } | GridError::Io { path, .. } => path == p,
        _ => false,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn categorical_round_trip(w in 1usize..30, h in 1usize..30, seed in 0usize..1000) {
        let dir = tmpdir("rt");
        let g = GridGeometry::new(-1.0, 2.5, 0.5, w, h).unwrap();
        let grid = Raster::from_vec(g, (0..w * h).map(|i| FocalSet::from_bits_retain(((i * 31 + seed) % 16) as u8)).collect()).unwrap();
        let p = dir.path().join("g.npy");
        io::save_categorical(&grid, &p).unwrap();
        prop_assert_eq!(io::load_categorical(&p).unwrap(), grid);
    }
}

#[test]
fn dense_and_map_round_trip() {
    let dir = tmpdir("dense");
    let d = sample_dense(7, 5);
    let p = dir.path().join("d.npy");
    io::save_dense(&d, &p).unwrap();
    assert_eq!(io::load_dense(&p).unwrap(), d);
    assert_eq!(io::read_geometry(&p).unwrap(), *d.geometry());

    let g = GridGeometry::new(0.0, 0.0, 1.0, 3, 2).unwrap();
    let sets = [
        MapSet::P,
        MapSet::I,
        MapSet::S,
        MapSet::THETA,
        MapSet::I | MapSet::S,
        MapSet::P | MapSet::S,
    ];
    let m: MapGrid = Raster::from_vec(g, sets.to_vec()).unwrap();
    let pm = dir.path().join("m.npy");
    io::save_map(&m, &pm).unwrap();
    assert_eq!(io::load_map(&pm).unwrap(), m);
    // Stored as refined Θ sets: P is 9.
    let arr = npy::read(&pm).unwrap();
    // North up: numpy row 0 is grid row 1, so byte 3 is grid cell (0, 0) = P.
    assert_eq!(arr.data[3], FocalSet::P.bits());
}

#[test]
fn files_are_north_up_with_documented_layout() {
    let dir = tmpdir("layout");
    let mut grid = CategoricalGrid::filled(
        GridGeometry::new(0.0, 0.0, 1.0, 3, 2).unwrap(),
        FocalSet::THETA,
    );
    grid[(0, 0)] = FocalSet::F; // south-west
    grid[(2, 1)] = FocalSet::D; // north-east
    let p = dir.path().join("c.npy");
    io::save_categorical(&grid, &p).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let hlen = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + hlen) % 64, 0);
    let header = std::str::from_utf8(&bytes[10..10 + hlen]).unwrap();
    assert!(
        header.contains("'descr': '|u1'") && header.contains("'shape': (2, 3)"),
        "{header}"
    );
    // numpy row 0 is north: [D at col 2], then the south row [F at col 0].
    assert_eq!(&bytes[10 + hlen..], &[15, 15, 8, 1, 15, 15]);
    let side: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sidecar_path(&p)).unwrap()).unwrap();
    assert_eq!(side["row_order"], "north_up");
    assert_eq!(side["frame"], "ENU");
    assert_eq!(side["set_order"][9], "P");

    let d = sample_dense(2, 2);
    let pd = dir.path().join("d.npy");
    io::save_dense(&d, &pd).unwrap();
    let arr = npy::read(&pd).unwrap();
    assert_eq!(arr.shape, vec![2, 2, 16]);
    let v = arr.to_f32().unwrap();
    // numpy [0, 1, k] is grid cell (1, 1), layer k = focal set with bits k.
    assert_eq!(&v[16..32], d[(1, 1)].as_array());
}

#[test]
fn south_up_files_from_other_tools_load() {
    let dir = tmpdir("south");
    let grid = sample_cat(4, 3);
    let p = dir.path().join("c.npy");
    io::save_categorical(&grid, &p).unwrap();
    // Rewrite as south-up: flip the rows and the sidecar's row order.
    let arr = npy::read(&p).unwrap();
    let flipped: Vec<u8> = arr.data.chunks(4).rev().flatten().copied().collect();
    npy::write(&p, npy::Dtype::U8, &[3, 4], &flipped).unwrap();
    let sp = sidecar_path(&p);
    let s = std::fs::read_to_string(&sp)
        .unwrap()
        .replace("north_up", "south_up");
    std::fs::write(&sp, s).unwrap();
    assert_eq!(io::load_categorical(&p).unwrap(), grid);
}

fn saved(dir: &Path) -> PathBuf {
    let p = dir.join("g.npy");
    io::save_categorical(&sample_cat(4, 3), &p).unwrap();
    p
}

#[test]
fn unknown_sidecar_fields_are_rejected() {
    let dir = tmpdir("unknown");
    let p = saved(dir.path());
    let sp = sidecar_path(&p);
    let s = std::fs::read_to_string(&sp)
        .unwrap()
        .replacen('{', "{\n  \"colour\": \"red\",", 1);
    std::fs::write(&sp, s).unwrap();
    let e = io::load_categorical(&p).unwrap_err();
    assert!(names_file(&e, &sp), "{e}");
    assert!(e.to_string().contains("colour"), "{e}");
}

#[test]
fn bad_sidecar_values_are_rejected() {
    let dir = tmpdir("badside");
    let p = saved(dir.path());
    let sp = sidecar_path(&p);
    let good = std::fs::read_to_string(&sp).unwrap();
    for (from, to) in [
        ("\"ENU\"", "\"NED\""),
        ("\"categorical\"", "\"dense\""),
        ("0.5", "-0.5"),
        ("\"width\": 4", "\"width\": 5"),
    ] {
        std::fs::write(&sp, good.replacen(from, to, 1)).unwrap();
        let e = io::load_categorical(&p).unwrap_err();
        let named = names_file(&e, &sp) || names_file(&e, &p);
        assert!(named, "{from}->{to}: {e}");
    }
    std::fs::remove_file(&sp).unwrap();
    assert!(matches!(io::load_categorical(&p), Err(GridError::Io { path, .. }) if path == sp));
}

#[test]
fn wrong_shape_dtype_truncation_and_values_are_rejected() {
    let dir = tmpdir("badnpy");
    let p = saved(dir.path());
    let cases: Vec<(&str, Vec<u8>)> = {
        let mut wrong_shape = Vec::new();
        npy::write_header(&mut wrong_shape, npy::Dtype::U8, &[4, 3]).unwrap();
        wrong_shape.extend([1u8; 12]);
        let mut wrong_dtype = Vec::new();
        npy::write_header(&mut wrong_dtype, npy::Dtype::F32, &[3, 4]).unwrap();
        wrong_dtype.extend([0u8; 48]);
        let good = std::fs::read(&p).unwrap();
        let truncated = good[..good.len() - 5].to_vec();
        let mut bad_value = good.clone();
        *bad_value.last_mut().unwrap() = 16;
        let mut i8_descr = good.clone();
        let at = i8_descr.windows(3).position(|w| w == b"|u1").unwrap();
        i8_descr[at + 1] = b'i';
        vec![
            ("shape", wrong_shape),
            ("dtype", wrong_dtype),
            ("truncated", truncated),
            ("value 16", bad_value),
            ("dtype '|i1'", i8_descr),
            ("magic", b"hello".to_vec()),
        ]
    };
    for (what, bytes) in cases {
        std::fs::write(&p, &bytes).unwrap();
        let e = io::load_categorical(&p).unwrap_err();
        assert!(names_file(&e, &p), "{what}: {e}");
        assert!(e.to_string().contains(what), "{what}: {e}");
    }
}

#[test]
fn invalid_dense_mass_is_rejected() {
    let dir = tmpdir("badmass");
    let p = dir.path().join("d.npy");
    io::save_dense(&sample_dense(2, 2), &p).unwrap();
    let mut bytes = std::fs::read(&p).unwrap();
    let n = bytes.len();
    bytes[n - 4..].copy_from_slice(&0.5f32.to_le_bytes()); // m(Θ) of the last cell: sum ≠ 1
    std::fs::write(&p, &bytes).unwrap();
    let e = io::load_dense(&p).unwrap_err();
    assert!(names_file(&e, &p) && e.to_string().contains("sum"), "{e}");
    // A categorical file is not a dense grid.
    let pc = dir.path().join("c.npy");
    io::save_categorical(&sample_cat(2, 2), &pc).unwrap();
    assert!(io::load_dense(&pc).is_err());
}

#[test]
fn failing_write_leaves_no_partial_file() {
    let dir = tmpdir("atomic");
    let p = dir.path().join("half.npy");
    let r = io::atomic::write_atomic(&p, |w| {
        use std::io::Write;
        w.write_all(&[7u8; 3 << 20])?; // more than the buffer: bytes reach the temp file
        Err(std::io::Error::other("simulated crash"))
    });
    assert!(matches!(r, Err(GridError::Io { ref path, .. }) if path == &p));
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no file left behind"
    );
    // An existing file survives a failed overwrite.
    let grid = sample_cat(3, 3);
    io::save_categorical(&grid, &p).unwrap();
    let before = std::fs::read(&p).unwrap();
    let r = io::atomic::write_atomic(&p, |_| Err(std::io::Error::other("no")));
    assert!(r.is_err());
    assert_eq!(std::fs::read(&p).unwrap(), before);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2); // .npy + .json
                                                                   // Writing into a missing directory is an I/O error naming the file.
    let missing = dir.path().join("nope").join("g.npy");
    assert!(
        matches!(io::save_categorical(&grid, &missing), Err(GridError::Io { path, .. }) if path == missing)
    );
}

#[test]
fn ros_export_values_and_yaml() {
    let dir = tmpdir("ros");
    let mut grid = CategoricalGrid::filled(
        GridGeometry::new(-2.0, 3.0, 0.5, 3, 2).unwrap(),
        FocalSet::THETA,
    );
    grid[(0, 0)] = FocalSet::F;
    grid[(1, 0)] = FocalSet::I;
    grid[(2, 0)] = FocalSet::P;
    grid[(0, 1)] = FocalSet::D;
    grid[(1, 1)] = FocalSet::EMPTY;
    let y = dir.path().join("map.yaml");
    let img = ros::save_ros_map(&grid, &y, ros::RosImage::Pgm).unwrap();
    assert_eq!(img, dir.path().join("map.pgm"));
    let bytes = std::fs::read(&img).unwrap();
    let header = b"P5\n3 2\n255\n";
    assert_eq!(&bytes[..header.len()], header);
    // First image line is north: D occupied, ∅ unknown, Θ unknown; then F free, I occupied, P free.
    assert_eq!(&bytes[header.len()..], &[0, 205, 205, 254, 0, 254]);
    let yaml = std::fs::read_to_string(&y).unwrap();
    assert!(
        yaml.contains("image: map.pgm")
            && yaml.contains("resolution: 0.5")
            && yaml.contains("origin: [-2.0, 3.0, 0.0]"),
        "{yaml}"
    );

    let png = ros::save_ros_map(&grid, &dir.path().join("map2.yaml"), ros::RosImage::Png).unwrap();
    let back = image::open(&png).unwrap().to_luma8();
    assert_eq!(back.as_raw(), &vec![0, 205, 205, 254, 0, 254]);
}

#[test]
fn headers_as_numpy_writes_them_parse() {
    // The exact header numpy 2 writes for np.zeros((2, 3, 16), np.float32).
    let dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3, 16), }";
    let mut header = dict.to_string();
    header.push_str(&" ".repeat(118 - dict.len() - 1));
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend((header.len() as u16).to_le_bytes());
    bytes.extend(header.as_bytes());
    bytes.extend(vec![0u8; 2 * 3 * 16 * 4]);
    let a = npy::parse(&bytes).unwrap();
    assert_eq!(
        (a.dtype, a.shape.clone()),
        (npy::Dtype::F32, vec![2, 3, 16])
    );
    // Our writer produces the same bytes.
    let mut ours = Vec::new();
    npy::write_header(&mut ours, npy::Dtype::F32, &[2, 3, 16]).unwrap();
    assert_eq!(ours, bytes[..128]);
    // Version 2.0 (u32 header length) and a 1-D shape also parse.
    let dict = "{'descr': '|u1', 'fortran_order': False, 'shape': (4,), }";
    let mut v2 = b"\x93NUMPY\x02\x00".to_vec();
    v2.extend((dict.len() as u32 + 1).to_le_bytes());
    v2.extend(dict.as_bytes());
    v2.push(b'\n');
    v2.extend([1, 2, 3, 4]);
    let a = npy::parse(&v2).unwrap();
    assert_eq!(
        (a.shape.clone(), a.data.clone()),
        (vec![4], vec![1, 2, 3, 4])
    );
    // Fortran order and big-endian floats are refused.
    let mut fortran = bytes.clone();
    let at = fortran.windows(5).position(|w| w == b"False").unwrap();
    fortran[at..at + 5].copy_from_slice(b"True ");
    assert!(npy::parse(&fortran).unwrap_err().contains("Fortran"));
    let mut big = bytes.clone();
    let at = big.windows(3).position(|w| w == b"<f4").unwrap();
    big[at] = b'>';
    assert!(npy::parse(&big).unwrap_err().contains("dtype"));
}

#[cfg(unix)]
#[test]
fn written_files_are_world_readable() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tmpdir("perm");
    let p = saved(dir.path());
    for f in [p.clone(), sidecar_path(&p)] {
        let mode = std::fs::metadata(&f).unwrap().permissions().mode();
        assert_eq!(mode & 0o044, 0o044, "{} has mode {mode:o}", f.display());
    }
}

#[test]
fn a_missing_array_is_named_not_its_sidecar() {
    let dir = std::env::temp_dir().join(format!("cogrid-io-missing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("x.npy");
    let err = cogrid_grid::io::load_categorical(&path).unwrap_err();
    match &err {
        GridError::Io { path: p, .. } => assert_eq!(p, &path),
        other => panic!("expected an I/O error on x.npy, got {other:?}"),
    }
    assert!(err.to_string().contains("x.npy"), "{err}");
    assert!(!err.to_string().contains("x.json"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
