//! Streaming decoding of a continuous simulated signal with contacts appearing and leaving.
use tactile::array::{ReadOptions, SensorArray};
use tactile::circuit::Touch;
use tactile::decoding::DecoderOptions;
use tactile::error::TactileError;
use tactile::streaming::{decode_stream, StreamDecoder, StreamOptions};

/// The contacts in force at time t along a timeline.
fn truth_at(timeline: &[(f64, Vec<Touch>)], t: f64) -> Vec<Touch> {
    let mut cur = Vec::new();
    for (tt, touches) in timeline {
        if *tt <= t {
            cur = touches.clone();
        }
    }
    cur.sort_by_key(|c| c.label);
    cur
}

/// 80 ms of a 12-bit, noisy signal, contacts changing at odd times; frames of 5 ms with hops of
/// 5 ms and 2.5 ms. Every frame that starts after the last change decodes the right labels;
/// every frame that starts >= 2 ms (a settle) after it has positions within 0.01; each change is
/// seen by hop + window after it; blocks of any size give the same frames.
#[test]
fn contacts_appearing_and_leaving_are_tracked_within_the_latency_bound() {
    let arr = SensorArray::example().unwrap();
    let timeline = vec![
        (0.0, vec![Touch::new(2, 0.3)]),
        (12.3e-3, vec![Touch::new(2, 0.3), Touch::new(5, 0.8)]),
        (31.7e-3, vec![Touch::new(5, 0.8)]),
        (
            44.1e-3,
            vec![Touch::new(5, 0.8), Touch::new(6, 0.45), Touch::new(0, 0.6)],
        ),
        (61.9e-3, vec![]),
    ];
    let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    let (record, drive) = arr.stream(&timeline, 16, &opts, 5).unwrap();
    let changes: Vec<f64> = timeline.iter().skip(1).map(|e| e.0).collect();
    for hop in [5e-3, 2.5e-3] {
        let so = StreamOptions { window: 5e-3, hop };
        let frames = decode_stream(
            arr.calibrate(),
            DecoderOptions::default(),
            drive.clone(),
            &record.samples,
            record.sample_rate,
            record.t0,
            so,
        )
        .unwrap();
        let expect_frames = ((80e-3 - 5e-3) / hop).round() as usize + 1;
        assert_eq!(frames.len(), expect_frames);
        let mut worst: f64 = 0.0;
        for f in &frames {
            let last_change = timeline
                .iter()
                .map(|e| e.0)
                .filter(|&t| t <= f.start + 1e-12)
                .fold(0.0, f64::max);
            let straddles = changes.iter().any(|&t| t > f.start && t < f.end);
            if straddles {
                continue;
            }
            let want = truth_at(&timeline, f.start);
            let got: Vec<usize> = f.contacts.iter().map(|c| c.label).collect();
            let want_labels: Vec<usize> = want.iter().map(|t| t.label).collect();
            assert_eq!(
                got, want_labels,
                "hop {hop}: frame {} at {}",
                f.index, f.start
            );
            if f.start >= last_change + 2e-3 {
                for (c, t) in f.contacts.iter().zip(&want) {
                    worst = worst.max((c.position - t.position).abs());
                }
            }
        }
        assert!(
            worst < 0.002,
            "hop {hop}: worst settled position error {worst}"
        );
        // Latency: each change is reflected (events) by a frame ending within hop + window.
        let bound = hop + 5e-3;
        for (k, &tc) in changes.iter().enumerate() {
            let want: Vec<usize> = truth_at(&timeline, tc).iter().map(|t| t.label).collect();
            let first = frames
                .iter()
                .find(|f| {
                    f.start >= tc - 1e-12
                        && f.contacts.iter().map(|c| c.label).collect::<Vec<_>>() == want
                })
                .unwrap_or_else(|| panic!("change {k} never decoded"));
            let latency = first.end - tc;
            assert!(
                latency <= bound + 1e-12,
                "hop {hop}: change {k} at {tc} seen at {} (latency {latency} > {bound})",
                first.end
            );
        }
        // The events follow the label sets of consecutive frames.
        let appeared: usize = frames.iter().map(|f| f.appeared.len()).sum();
        let left: usize = frames.iter().map(|f| f.left.len()).sum();
        assert_eq!((appeared, left), (4, 4), "hop {hop}: spurious events");
        // Feeding the same signal in odd-sized blocks gives the same frames.
        let mut s = StreamDecoder::new(
            arr.calibrate(),
            DecoderOptions::default(),
            drive.clone(),
            record.sample_rate,
            record.t0,
            so,
        )
        .unwrap();
        assert!((s.latency_bound() - bound).abs() < 1e-12);
        let mut again = Vec::new();
        for block in record.samples.chunks(977) {
            again.extend(s.push(block).unwrap());
        }
        assert_eq!(again, frames);
    }
}

#[test]
fn bad_stream_parameters_are_errors() {
    let arr = SensorArray::example().unwrap();
    let opts = ReadOptions::new(2e-3, 5e-3);
    let (record, drive) = arr
        .stream(&[(0.0, vec![Touch::new(1, 0.5)])], 2, &opts, 0)
        .unwrap();
    let new = |window: f64, hop: f64| {
        StreamDecoder::new(
            arr.calibrate(),
            DecoderOptions::default(),
            drive.clone(),
            record.sample_rate,
            0.0,
            StreamOptions { window, hop },
        )
    };
    assert!(new(5e-3, 5e-3).is_ok());
    // A frame that does not hold whole cycles of every tone.
    let e = new(2.5e-3, 2.5e-3);
    assert!(
        matches!(e, Err(TactileError::OffGridTone { .. })),
        "{e:?} at {} Hz",
        record.sample_rate
    );
    assert!(matches!(
        new(5e-3, 10e-3),
        Err(TactileError::OutOfRange { .. })
    ));
    assert!(new(5e-3, 0.0).is_err());
    assert!(new(5e-3, 1.0e-6).is_err()); // not a whole number of samples
    let mut s = new(5e-3, 5e-3).unwrap();
    assert!(s.push(&[0.0, f64::NAN]).is_err());
    assert!(arr
        .stream(&[(0.0, vec![]), (-1.0, vec![])], 2, &opts, 0)
        .is_err());
    assert!(arr
        .stream(&[(1e-3, vec![]), (0.5e-3, vec![])], 2, &opts, 0)
        .is_err());
    assert!(arr.stream(&[], 0, &opts, 0).is_err());
    assert!(arr
        .stream(&[(0.0, vec![Touch::new(9, 0.5)])], 2, &opts, 0)
        .is_err());
}
