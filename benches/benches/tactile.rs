//! Benchmarks of the tactile crate on the docs/tactile-model.md §6 design (8 elements, 10 kHz x1.3,
//! L = 10 mH, 2 ms settle, 5 ms window, 12-bit ADC, +-2 % tolerances, calibrated).
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;
use tactile::array::{ReadOptions, SensorArray};
use tactile::circuit::Touch;
use tactile::crb::cramer_rao;
use tactile::decoding::{Decoder, DecoderOptions};
use tactile::montecarlo::{self, ScenarioSpec};
use tactile::simulation::lock_in_many;
use tactile::streaming::{StreamDecoder, StreamOptions};

fn touches() -> Vec<Touch> {
    vec![
        Touch::new(1, 0.2),
        Touch::new(3, 0.7),
        Touch::new(5, 0.4),
        Touch::new(6, 0.9),
    ]
}

fn bench_decode(c: &mut Criterion) {
    let arr = SensorArray::example().unwrap();
    let dec = Decoder::new(arr.calibrate());
    let reading = arr
        .read(
            &touches(),
            &ReadOptions::new(2e-3, 5e-3).with_adc(Some(12)),
            7,
        )
        .unwrap();
    c.bench_function("tactile/decode_8_elements_4_contacts_12bit", |b| {
        b.iter(|| black_box(dec.decode(black_box(&reading)).unwrap()))
    });
    // Same-run baseline: the admittance fit alone, without the maximum-likelihood refinement.
    let plain = Decoder::with_options(
        arr.calibrate(),
        DecoderOptions {
            refine: false,
            ..DecoderOptions::default()
        },
    );
    c.bench_function(
        "tactile/decode_8_elements_4_contacts_12bit_plain_fit",
        |b| b.iter(|| black_box(plain.decode(black_box(&reading)).unwrap())),
    );
    let touches = touches();
    let opts = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    c.bench_function("tactile/cramer_rao_8_elements_4_contacts", |b| {
        b.iter(|| black_box(cramer_rao(&arr, black_box(&touches), &opts).unwrap()))
    });
}

fn bench_simulation(c: &mut Criterion) {
    let arr = SensorArray::example().unwrap();
    let t = touches();
    let steady = ReadOptions::new(2e-3, 5e-3).steady();
    c.bench_function("tactile/steady_state_reading", |b| {
        b.iter(|| black_box(arr.read(black_box(&t), &steady, 0).unwrap()))
    });
    let td = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    c.bench_function("tactile/time_domain_reading_12bit", |b| {
        b.iter(|| black_box(arr.read(black_box(&t), &td, 7).unwrap()))
    });
}

fn bench_monte_carlo(c: &mut Criterion) {
    let arr = SensorArray::example().unwrap();
    let cal = arr.calibrate();
    let read = ReadOptions::new(2e-3, 5e-3).with_adc(Some(12));
    let spec = ScenarioSpec::new(64, 4, 3);
    let mut g = c.benchmark_group("tactile/monte_carlo");
    g.throughput(Throughput::Elements(spec.scenarios as u64));
    g.sample_size(10);
    for threads in [1usize, 2] {
        let pool = montecarlo::thread_pool(threads).unwrap();
        g.bench_function(format!("scenarios_{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| black_box(montecarlo::run(&arr, &cal, &read, &spec).unwrap()))
            })
        });
    }
    g.finish();
}

/// One frame of the streaming decoder (5 ms frame, 4 contacts, 12-bit): the lock-in of the
/// frame's 1276 samples and the steady-state decode, against the frame's own length. The ratio
/// (decode time / frame length) is printed from a same-run timing of the same call; the lock-in
/// alone is the baseline.
fn bench_stream(c: &mut Criterion) {
    let arr = SensorArray::example().unwrap();
    let window = 5e-3;
    let opts = ReadOptions::new(2e-3, window).with_adc(Some(12));
    let (record, drive) = arr.stream(&[(0.0, touches())], 3, &opts, 7).unwrap();
    let s = StreamDecoder::new(
        arr.calibrate(),
        DecoderOptions::default(),
        drive.clone(),
        record.sample_rate,
        record.t0,
        StreamOptions {
            window,
            hop: window,
        },
    )
    .unwrap();
    let m = s.frame_samples();
    let frame = &record.samples[2 * m..3 * m];
    let start = 2.0 * window;
    assert_eq!(s.decode_frame(frame, start).unwrap().contacts.len(), 4);
    c.bench_function("tactile/stream_frame_5ms_8_elements_4_contacts", |b| {
        b.iter(|| black_box(s.decode_frame(black_box(frame), start).unwrap()))
    });
    c.bench_function("tactile/stream_frame_5ms_lock_in_only", |b| {
        b.iter(|| {
            black_box(lock_in_many(
                black_box(frame),
                start,
                record.sample_rate,
                &drive.tones,
            ))
        })
    });
    let reps = 2000;
    let mut per: Vec<f64> = (0..5)
        .map(|_| {
            let t = std::time::Instant::now();
            for _ in 0..reps {
                black_box(s.decode_frame(black_box(frame), start).unwrap());
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .collect();
    per.sort_by(f64::total_cmp);
    println!(
        "tactile/stream: decode per 5 ms frame {:.2} us = {:.3} % of the frame (median of 5 x {reps})",
        per[2] * 1e6,
        100.0 * per[2] / window
    );
}

criterion_group!(
    benches,
    bench_decode,
    bench_simulation,
    bench_monte_carlo,
    bench_stream
);
criterion_main!(benches);
