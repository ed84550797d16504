//! The DAG runner's invalidation rules, on small test stages.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use landscaper::dag::{CacheState, Dag, Node, RunError};
use landscaper_cache::Store;
use serde_json::json;

/// Counts how often each test stage really ran.
#[derive(Default)]
struct Counts {
    a: AtomicUsize,
    b: AtomicUsize,
    c: AtomicUsize,
    d: AtomicUsize,
}

struct Setup {
    a_param: f64,
    b_param: f64,
    b_version: u32,
    file: std::path::PathBuf,
}

/// a(file, a_param) → b(b_param) → c(); d() → c; d is independent of a and b.
fn dag(s: &Setup, counts: &Arc<Counts>) -> (Dag, [petgraph::graph::NodeIndex; 4]) {
    let mut dag = Dag::new();
    let (ca, cb, cc, cd) = (counts.clone(), counts.clone(), counts.clone(), counts.clone());
    let file = s.file.clone();
    let a_param = s.a_param;
    let a = dag.add(
        Node::new(
            "a",
            1,
            json!({ "a_param": s.a_param }),
            move |_, _| {
                ca.a.fetch_add(1, Ordering::SeqCst);
                let text = std::fs::read_to_string(&file).map_err(|e| RunError::Input(e.to_string()))?;
                Ok(format!("{text}*{a_param}"))
            },
            |o: &String| json!({ "len": o.len() }),
        )
        .with_files(vec![s.file.clone()]),
        &[],
    );
    let b_param = s.b_param;
    let b = dag.add(
        Node::new(
            "b",
            s.b_version,
            json!({ "b_param": s.b_param }),
            move |i, _| {
                cb.b.fetch_add(1, Ordering::SeqCst);
                Ok(format!("{}+{b_param}", i.get::<String>(0)))
            },
            |_: &String| json!({}),
        ),
        &[a],
    );
    let d = dag.add(
        Node::new(
            "d",
            1,
            json!(null),
            move |_, _| {
                cd.d.fetch_add(1, Ordering::SeqCst);
                Ok(vec![1u32, 2, 3])
            },
            |_: &Vec<u32>| json!({}),
        ),
        &[],
    );
    let c = dag.add(
        Node::new(
            "c",
            1,
            json!({}),
            move |i, _| {
                cc.c.fetch_add(1, Ordering::SeqCst);
                Ok(format!("{}|{:?}", i.get::<String>(0), i.get::<Vec<u32>>(1)))
            },
            |_: &String| json!({}),
        ),
        &[b, d],
    );
    (dag, [a, b, c, d])
}

fn states(
    dag: &mut Dag,
    store: &Store,
    want: &[petgraph::graph::NodeIndex],
) -> (Vec<(String, CacheState)>, Option<String>) {
    let run = dag.run(Some(store), want, true).unwrap();
    let recs = run.records(dag).into_iter().map(|r| (r.name.to_string(), r.cache)).collect();
    let c = want.first().and_then(|n| run.output::<String>(*n).cloned());
    (recs, c)
}

fn state_of(recs: &[(String, CacheState)], name: &str) -> CacheState {
    recs.iter().find(|(n, _)| n == name).unwrap().1
}

fn setup(dir: &std::path::Path) -> Setup {
    let file = dir.join("input.txt");
    std::fs::write(&file, "hello").unwrap();
    Setup { a_param: 1.0, b_param: 0.4, b_version: 1, file }
}

#[test]
fn cold_then_warm_then_one_parameter() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(&dir.path().join("cache")).unwrap();
    let mut s = setup(dir.path());
    let counts = Arc::new(Counts::default());

    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, out) = states(&mut g, &store, &[c]);
    assert!(recs.iter().all(|(_, st)| *st == CacheState::Miss), "{recs:?}");
    assert_eq!(out.as_deref(), Some("hello*1+0.4|[1, 2, 3]"));

    // Warm: everything hits, nothing runs; c is decoded from the cache.
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, out) = states(&mut g, &store, &[c]);
    assert!(recs.iter().all(|(_, st)| *st == CacheState::Hit), "{recs:?}");
    assert_eq!(out.as_deref(), Some("hello*1+0.4|[1, 2, 3]"));
    assert_eq!([counts.a.load(Ordering::SeqCst), counts.b.load(Ordering::SeqCst)], [1, 1]);

    // Changing b's parameter reruns b and c only; a is loaded, not rerun.
    s.b_param = 0.3;
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, out) = states(&mut g, &store, &[c]);
    assert_eq!(state_of(&recs, "a"), CacheState::Hit);
    assert_eq!(state_of(&recs, "d"), CacheState::Hit);
    assert_eq!(state_of(&recs, "b"), CacheState::Miss);
    assert_eq!(state_of(&recs, "c"), CacheState::Miss);
    assert_eq!(out.as_deref(), Some("hello*1+0.3|[1, 2, 3]"));
    assert_eq!(counts.a.load(Ordering::SeqCst), 1);
    assert_eq!(counts.d.load(Ordering::SeqCst), 1);
    assert_eq!(counts.c.load(Ordering::SeqCst), 2);
}

#[test]
fn file_contents_version_and_upstream_params_invalidate_downstream() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(&dir.path().join("cache")).unwrap();
    let mut s = setup(dir.path());
    let counts = Arc::new(Counts::default());
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    states(&mut g, &store, &[c]);

    // New file contents: a, b, c rerun; d does not.
    std::fs::write(&s.file, "world").unwrap();
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, out) = states(&mut g, &store, &[c]);
    for (name, want) in
        [("a", CacheState::Miss), ("b", CacheState::Miss), ("c", CacheState::Miss), ("d", CacheState::Hit)]
    {
        assert_eq!(state_of(&recs, name), want, "{name}");
    }
    assert_eq!(out.as_deref(), Some("world*1+0.4|[1, 2, 3]"));

    // A new format version of b: b and c rerun.
    s.b_version = 2;
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, _) = states(&mut g, &store, &[c]);
    assert_eq!(state_of(&recs, "a"), CacheState::Hit);
    assert_eq!(state_of(&recs, "b"), CacheState::Miss);
    assert_eq!(state_of(&recs, "c"), CacheState::Miss);

    // An upstream parameter: everything below a reruns.
    s.a_param = 2.0;
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, out) = states(&mut g, &store, &[c]);
    assert_eq!(state_of(&recs, "a"), CacheState::Miss);
    assert_eq!(state_of(&recs, "c"), CacheState::Miss);
    assert_eq!(state_of(&recs, "d"), CacheState::Hit);
    assert_eq!(out.as_deref(), Some("world*2+0.4|[1, 2, 3]"));
}

#[test]
fn keys_depend_on_contents_not_on_paths() {
    let d1 = tempfile::tempdir().unwrap();
    let d2 = tempfile::tempdir().unwrap();
    let counts = Arc::new(Counts::default());
    let (mut g1, _) = dag(&setup(d1.path()), &counts);
    let (mut g2, _) = dag(&setup(d2.path()), &counts);
    let k1: Vec<_> = g1.resolve().unwrap().into_iter().map(|(_, k)| k).collect();
    let k2: Vec<_> = g2.resolve().unwrap().into_iter().map(|(_, k)| k).collect();
    assert_eq!(k1, k2);
    let mut s = setup(d1.path());
    s.a_param = 1.5;
    let (mut g3, [a, _, _, d]) = dag(&s, &counts);
    let k3: std::collections::BTreeMap<_, _> = g3.resolve().unwrap().into_iter().collect();
    let (mut g1, _) = dag(&setup(d1.path()), &counts);
    let k1: std::collections::BTreeMap<_, _> = g1.resolve().unwrap().into_iter().collect();
    assert_ne!(k1[&a], k3[&a], "a reads a_param");
    assert_eq!(k1[&d], k3[&d], "d does not");
}

#[test]
fn corrupt_or_truncated_blob_is_recomputed() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(&dir.path().join("cache")).unwrap();
    let mut s = setup(dir.path());
    let counts = Arc::new(Counts::default());
    let (mut g, [a, _, c, _]) = dag(&s, &counts);
    states(&mut g, &store, &[c]);
    let key_a = g.resolve().unwrap().into_iter().find(|(n, _)| *n == a).unwrap().1;
    let blob = store.root().join("a").join(format!("{}.blob", key_a.hex()));

    for damage in ["truncate", "flip"] {
        let bytes = std::fs::read(&blob).unwrap();
        let bad = match damage {
            "truncate" => bytes[..bytes.len() - 3].to_vec(),
            _ => {
                let mut b = bytes.clone();
                let last = b.len() - 1;
                b[last] ^= 1;
                b
            }
        };
        std::fs::write(&blob, bad).unwrap();
        // b must run (new parameter), so a must be loaded: the damage is found and a is recomputed.
        s.b_param += 1.0;
        let before = counts.a.load(Ordering::SeqCst);
        let (mut g, [_, _, c, _]) = dag(&s, &counts);
        let (recs, out) = states(&mut g, &store, &[c]);
        assert_eq!(state_of(&recs, "a"), CacheState::Miss, "{damage}");
        assert_eq!(counts.a.load(Ordering::SeqCst), before + 1, "{damage}");
        assert_eq!(out.unwrap(), format!("hello*1+{}|[1, 2, 3]", s.b_param));
        assert!(matches!(store.get("a", &key_a).unwrap(), landscaper_cache::Lookup::Hit(_)), "rewritten");
    }
}

#[test]
fn two_builds_share_one_cache_at_the_same_time() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(&dir.path().join("cache")).unwrap();
    let s = setup(dir.path());
    let outs: Vec<String> = std::thread::scope(|sc| {
        let hs: Vec<_> = (0..4)
            .map(|_| {
                sc.spawn(|| {
                    let counts = Arc::new(Counts::default());
                    let (mut g, [_, _, c, _]) = dag(&s, &counts);
                    let (_, out) = states(&mut g, &store, &[c]);
                    out.unwrap()
                })
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(outs.iter().all(|o| o == "hello*1+0.4|[1, 2, 3]"), "{outs:?}");
    let counts = Arc::new(Counts::default());
    let (mut g, [_, _, c, _]) = dag(&s, &counts);
    let (recs, _) = states(&mut g, &store, &[c]);
    assert!(recs.iter().all(|(_, st)| *st == CacheState::Hit));
}

#[test]
fn no_cache_runs_everything() {
    let dir = tempfile::tempdir().unwrap();
    let s = setup(dir.path());
    let counts = Arc::new(Counts::default());
    for _ in 0..2 {
        let (mut g, [_, _, c, _]) = dag(&s, &counts);
        let run = g.run(None, &[c], true).unwrap();
        assert!(run.records(&g).iter().all(|r| r.cache == CacheState::Miss));
    }
    assert_eq!(counts.a.load(Ordering::SeqCst), 2);
}

/// ARCHITECTURE.md draws the pipeline's DAG from the code: its `dot` block
/// is what `landscaper stages configs/andorra.json --dot` prints.
#[test]
fn the_architecture_page_draws_the_dag_the_code_builds() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let cfg = landscaper_model::Config::load(&root.join("configs/andorra.json")).expect("the example config");
    let dot = landscaper::pipeline::Pipeline::new(&cfg).dag.dot();
    let page = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let block = page.split("```dot\n").nth(1).and_then(|b| b.split("```").next()).expect("a ```dot block");
    assert_eq!(block, dot, "ARCHITECTURE.md's DAG is stale: paste `landscaper stages configs/andorra.json --dot`");
}
