use super::*;

fn tags(pairs: &[(&'static str, &'static str)]) -> Vec<(&'static str, &'static str)> {
    pairs.to_vec()
}

fn classes_of(pairs: &[(&'static str, &'static str)]) -> Result<Vec<Class>, Skip> {
    let t = tags(pairs);
    classes(t.iter().copied())
}

#[test]
fn power_forms_as_written_in_osm() {
    assert_eq!(power_kw("22 kW"), Some(22.0));
    assert_eq!(power_kw("50kW"), Some(50.0));
    assert_eq!(power_kw("11000 W"), Some(11.0));
    assert_eq!(power_kw("22"), Some(22.0));
    assert_eq!(power_kw("11000"), Some(11.0));
    assert_eq!(power_kw("3.7 kW;11 kW"), Some(11.0));
    assert_eq!(power_kw("7,4 kW"), Some(7.4));
    assert_eq!(power_kw("22 KW"), Some(22.0));
    assert_eq!(power_kw("22 kVA"), Some(22.0));
    assert_eq!(power_kw("0.35 MW"), Some(350.0));
    assert_eq!(power_kw("fast"), None);
    assert_eq!(power_kw("22 kWh"), None);
    assert_eq!(power_kw(""), None);
    assert_eq!(power_kw("0 kW"), None);
}

#[test]
fn socket_types_map_to_plug_names() {
    assert_eq!(plug_name("type2"), "Type2");
    assert_eq!(plug_name("type2_combo"), "CCS");
    assert_eq!(plug_name("chademo"), "CHAdeMO");
    assert_eq!(plug_name("type1"), "Type1");
    assert_eq!(plug_name("type1_combo"), "CCS1");
    assert_eq!(plug_name("tesla_supercharger"), "Tesla");
    assert_eq!(plug_name("schuko"), "Schuko");
    assert_eq!(plug_name("something_new"), "something_new");
}

#[test]
fn one_power_class_takes_capacity_for_points() {
    let c = classes_of(&[
        ("amenity", "charging_station"),
        ("charging_station:output", "11000 W"),
        ("socket:type2", "4"),
        ("capacity", "2"),
    ]);
    let want = vec![Class {
        power_kw: 11.0,
        plugs: vec!["Type2".into()],
        points: 2,
    }];
    assert_eq!(c, Ok(want));
}

#[test]
fn without_capacity_the_socket_counts_give_the_points() {
    let c = classes_of(&[("socket:type2", "2"), ("socket:type2:output", "22 kW")]);
    assert_eq!(c.map(|c| c[0].points), Ok(2));
}

#[test]
fn sockets_of_different_power_make_one_class_each() {
    let c = classes_of(&[
        ("socket:type2", "1"),
        ("socket:type2:output", "22 kW"),
        ("socket:chademo", "1"),
        ("socket:chademo:output", "50 kW"),
        ("socket:type2_combo", "2"),
        ("socket:type2_combo:output", "150kW"),
        ("capacity", "4"),
    ])
    .unwrap_or_default();
    let got: Vec<(f64, Vec<String>, u32)> = c
        .into_iter()
        .map(|c| (c.power_kw, c.plugs, c.points))
        .collect();
    assert_eq!(
        got,
        vec![
            (150.0, vec!["CCS".to_string()], 2),
            (50.0, vec!["CHAdeMO".to_string()], 1),
            (22.0, vec!["Type2".to_string()], 1),
        ]
    );
}

#[test]
fn sockets_of_equal_power_share_a_class() {
    let c = classes_of(&[
        ("socket:type2_combo", "2"),
        ("socket:chademo", "1"),
        ("charging_station:output", "50 kW"),
    ])
    .unwrap_or_default();
    assert_eq!(c.len(), 1);
    assert_eq!(c[0].plugs, vec!["CCS".to_string(), "CHAdeMO".to_string()]);
    assert_eq!(c[0].points, 3);
}

#[test]
fn sites_without_plugs_power_or_cars_are_skipped() {
    assert_eq!(classes_of(&[("capacity", "2")]), Err(Skip::NoSockets));
    assert_eq!(classes_of(&[("socket:type2", "2")]), Err(Skip::NoPower));
    assert_eq!(
        classes_of(&[("socket:type2", "no"), ("maxpower", "22")]),
        Err(Skip::NoSockets)
    );
    // Found by the fuzzer: 23 W rounds to 0.0 kW, which is no power.
    assert_eq!(
        classes_of(&[("socket:schuko", "1"), ("socket:schuko:output", "23 W")]),
        Err(Skip::NoPower)
    );
    let bike = [
        ("motorcar", "no"),
        ("socket:schuko", "1"),
        ("maxpower", "1"),
    ];
    assert_eq!(classes_of(&bike), Err(Skip::NotForCars));
}

#[test]
fn restricted_access_values() {
    for a in ["private", "no", "customers"] {
        assert!(is_restricted(Some(a)), "{a}");
    }
    for a in [None, Some("yes"), Some("public"), Some("destination")] {
        assert!(!is_restricted(a), "{a:?}");
    }
}

#[test]
fn address_from_addr_tags() {
    let t = tags(&[
        ("addr:street", "Marktplatz"),
        ("addr:housenumber", "3"),
        ("addr:postcode", "85000"),
        ("addr:city", "Testdorf"),
    ]);
    assert_eq!(address(t.iter().copied()), "Marktplatz 3, 85000 Testdorf");
    let full = tags(&[("addr:full", "Hauptstraße 1"), ("addr:city", "X")]);
    assert_eq!(address(full.iter().copied()), "Hauptstraße 1");
    assert_eq!(address(std::iter::empty()), "");
}
