//! Two contacts on one strip: resolved on a double-ended strip, flagged on a single-ended one.
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::{ContactModel, Touch};
use tactile::decoding::{Ambiguity, Decoder};
use tactile::error::TactileError;
use tactile::plan::FrequencyPlan;
use tactile::strips::{resolve, DoubleEnded, StripContacts};

const STRIPS: [DoubleEnded; 2] = [
    DoubleEnded { near: 0, far: 1 },
    DoubleEnded { near: 4, far: 5 },
];

fn array(contact: ContactModel) -> SensorArray {
    SensorArray::reference(ArraySpec {
        contact,
        double_ended: STRIPS.to_vec(),
        ..ArraySpec::example()
    })
    .unwrap()
}

/// 12-bit time-domain readings: two contacts on the double-ended strip 0 are both found (within
/// 0.01), one contact on strip 4 reads as one; two contacts on the single-ended strip 2 read as
/// one at the contact nearest the feed, with the span beyond it flagged as hidden.
#[test]
fn a_double_ended_strip_resolves_two_contacts_and_a_single_ended_one_flags_them() {
    let arr = array(ContactModel::default());
    let dec = Decoder::new(arr.calibrate());
    let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    for (seed, (a, b, c)) in [(0.2, 0.7, 0.4), (0.1, 0.35, 0.85), (0.55, 0.9, 0.15)]
        .into_iter()
        .enumerate()
    {
        let touches = [
            Touch::new(0, a),
            Touch::new(0, b),
            Touch::new(4, c),
            Touch::new(2, a),
            Touch::new(2, b),
        ];
        let reading = arr.read(&touches, &opts, seed as u64).unwrap();
        let d = dec.decode(&reading).unwrap();
        let strips = resolve(&d, &STRIPS, 0.02).unwrap();
        match strips[0].contacts {
            StripContacts::Two { first, second } => {
                assert!(
                    (first - a).abs() < 0.01 && (second - b).abs() < 0.01,
                    "{first}, {second} vs {a}, {b}"
                );
            }
            other => panic!("strip 0 should show two contacts, got {other:?}"),
        }
        match strips[1].contacts {
            StripContacts::One { position } => assert!((position - c).abs() < 0.01),
            other => panic!("strip 4 should show one contact, got {other:?}"),
        }
        // Single-ended strip 2: the contact nearest the feed, and the rest of the strip flagged.
        let s2 = d.contacts.iter().find(|k| k.label == 2).unwrap();
        assert!((s2.position - a).abs() < 0.01);
        assert!((s2.hidden_from - a).abs() < 0.01 && s2.hidden_from < b);
        assert_eq!(s2.ambiguity, Ambiguity::Single);
    }
    // Untouched strips show nothing; a touch given on a far end is an error.
    let r = arr.read(&[Touch::new(3, 0.5)], &opts, 9).unwrap();
    let s = resolve(&dec.decode(&r).unwrap(), &STRIPS, 0.02).unwrap();
    assert_eq!(s[0].contacts, StripContacts::None);
    let e = arr
        .read(&[Touch::new(1, 0.5)], &opts, 0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("far end"), "{e}");
}

/// With a contact resistance, two contacts on a single-ended strip give a resistance below any
/// single contact's: the decoder proves and flags it (Ambiguity::SeveralOnStrip).
#[test]
fn two_contacts_on_a_single_ended_strip_with_contact_resistance_are_flagged() {
    let arr = array(ContactModel {
        r_inf: 8.0,
        ..ContactModel::default()
    });
    let dec = Decoder::new(arr.calibrate());
    let r = arr
        .read(
            &[Touch::new(6, 0.02), Touch::new(6, 0.1)],
            &ReadOptions::new(2e-3, 5e-3).steady(),
            0,
        )
        .unwrap();
    let d = dec.decode(&r).unwrap();
    assert_eq!(d.contacts.len(), 1);
    assert_eq!(d.contacts[0].ambiguity, Ambiguity::SeveralOnStrip);
}

#[test]
fn bad_double_ended_strips_are_errors() {
    let plan = FrequencyPlan::geometric(8, 10e3, 1.3, 10e-3).unwrap();
    for bad in [
        vec![DoubleEnded { near: 0, far: 8 }],
        vec![DoubleEnded { near: 2, far: 2 }],
        vec![
            DoubleEnded { near: 0, far: 1 },
            DoubleEnded { near: 1, far: 3 },
        ],
    ] {
        let e = SensorArray::new(
            &plan,
            ArraySpec {
                double_ended: bad,
                ..ArraySpec::default()
            },
        );
        assert!(matches!(
            e,
            Err(TactileError::UnknownLabel { .. } | TactileError::Unsupported { .. })
        ));
    }
}
