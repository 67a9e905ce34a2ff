//! `<ref id=".."/>` resolution on the object graph: ids may sit on top-level or nested objects;
//! an id defined twice, a reference to an unknown id, and a reference cycle (an object that
//! contains itself, directly or through others) are errors. Whether the referenced object is of
//! a kind the referrer accepts is checked when the referrer is instantiated.

use std::collections::HashMap;

use crate::error::{LoadError, Result};
use crate::graph::Graph;

/// Resolves all references of `g` in place and rejects cycles.
pub fn run(g: &mut Graph) -> Result<()> {
    let mut ids: HashMap<String, usize> = HashMap::new();
    for (i, o) in g.objects.iter().enumerate() {
        if let Some(id) = &o.id {
            if let Some(&first) = ids.get(id) {
                let first_loc = &g.objects[first].loc;
                return Err(LoadError::new(
                    &o.loc,
                    format!("id '{id}' is already used by the object at {first_loc}"),
                ));
            }
            ids.insert(id.clone(), i);
        }
    }
    for o in &mut g.objects {
        for c in &mut o.children {
            if let Some((id, loc)) = &c.via_ref {
                c.object = *ids.get(id).ok_or_else(|| {
                    LoadError::new(loc, format!("reference to unknown id '{id}'"))
                })?;
            }
        }
    }
    check_cycles(g)
}

/// Depth-first search over child links (iterative, so deep graphs cannot overflow the stack).
fn check_cycles(g: &Graph) -> Result<()> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    let n = g.objects.len();
    let mut mark = vec![Mark::New; n];
    for start in 0..n {
        if mark[start] != Mark::New {
            continue;
        }
        // (object, next child to visit)
        let mut stack = vec![(start, 0usize)];
        mark[start] = Mark::Open;
        while let Some(top) = stack.last_mut() {
            let (o, next) = *top;
            top.1 += 1;
            let children = &g.objects[o].children;
            let Some(c) = children.get(next) else {
                mark[o] = Mark::Done;
                stack.pop();
                continue;
            };
            let Some(m) = mark.get(c.object).copied() else {
                continue;
            };
            match m {
                Mark::New => {
                    mark[c.object] = Mark::Open;
                    stack.push((c.object, 0));
                }
                Mark::Open => {
                    let names: Vec<String> = stack
                        .iter()
                        .skip_while(|(s, _)| *s != c.object)
                        .map(|(s, _)| name_of(g, *s))
                        .chain(std::iter::once(name_of(g, c.object)))
                        .collect();
                    let loc = c.loc(g).unwrap_or(&g.objects[o].loc);
                    return Err(LoadError::new(
                        loc,
                        format!("reference cycle: {}", names.join(" -> ")),
                    ));
                }
                Mark::Done => {}
            }
        }
    }
    Ok(())
}

fn name_of(g: &Graph, i: usize) -> String {
    let o = &g.objects[i];
    match &o.id {
        Some(id) => format!("'{id}'"),
        None => o.describe(),
    }
}
