//! The dynamics kernels allocate nothing once their `Workspace` exists: counted by a global
//! allocator that tallies the allocations of the test's own thread.

use chainacc::dynamics::{self, Model, Workspace};
use chainacc::urdf::{ChainSpec, load_chain};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        COUNT.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = COUNT.with(Cell::get);
    f();
    COUNT.with(Cell::get) - before
}

#[test]
fn kernels_do_not_allocate() {
    let spec = ChainSpec {
        base: Some("panda_link0".into()),
        tip: Some("panda_link8".into()),
        tool: None,
    };
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/reference/urdf/panda.urdf"
    );
    let chain = load_chain(path, &spec).unwrap();
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let (q, qd, qdd) = ([0.1; 7], [0.2; 7], [0.3; 7]);
    let tau = dynamics::rnea(&model, &mut ws, &q, &qd, &qdd).to_vec();
    let n = allocations(|| {
        for _ in 0..3 {
            dynamics::rnea(&model, &mut ws, &q, &qd, &qdd);
            dynamics::gravity_torque(&model, &mut ws, &q);
            dynamics::velocity_torque(&model, &mut ws, &q, &qd);
            dynamics::mass_matrix(&model, &mut ws, &q);
            dynamics::coriolis_matrix(&model, &mut ws, &q, &qd);
            dynamics::forward_dynamics(&model, &mut ws, &q, &qd, &tau).unwrap();
            dynamics::regressor(&model, &mut ws, &q, &qd, &qdd);
            dynamics::kinetic_energy(&model, &mut ws, &q, &qd);
            dynamics::potential_energy(&model, &mut ws, &q);
        }
    });
    assert_eq!(n, 0, "the kernels allocated {n} times");
    // The counter does count.
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);
}
