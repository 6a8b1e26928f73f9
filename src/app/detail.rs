//! How much hair the viewer's next frame draws, so that every machine sees
//! hair fast.
//!
//! A GPU frame cannot be interrupted: on a software adapter (Chromium's
//! SwiftShader WebGPU draws about 10 000 hair vertices a second on two
//! cores) a frame of the whole default look takes minutes, and every frame
//! queued behind it waits as long. So on an *adaptive* adapter (a software
//! one, or any whose last full frame took over [`SLOW_FRAME_MS`]) the
//! viewer draws two kinds of frame:
//!
//! - a **preview** while the view, the look or the clock changes, and for
//!   the very first frame: LOD's α is raised until the frame holds at most
//!   [`Detail::Preview`]'s vertex cap (LOD widens the strands it keeps, so
//!   the hair's coverage holds while its strands thin out);
//! - the **full** frame once nothing has changed for [`REST_DELAY_MS`] and
//!   the preview is on screen: the look as it asks to be drawn, capped on a
//!   software adapter at what [`SOFTWARE_FULL_FRAME_MS`] of its measured
//!   pace draws (and never over [`SOFTWARE_FULL_VERTICES`]), the first one
//!   at [`SOFTWARE_FIRST_FULL_VERTICES`]. A budget in
//!   time, not in vertices, because a software adapter's pace is the
//!   machine's: SwiftShader on two cores drew the same 400 000 vertices in
//!   45 s one day and 113 s another. While a full frame draws, the GPU
//!   process composites nothing else (the page's other content, a
//!   screenshot, the next page's first frame all wait), so its length is
//!   bounded where the machine is slow. The pace is the last full frame's
//!   milliseconds per vertex: a preview's is no guide, its fixed costs
//!   (the first one compiles every pipeline) are most of it (SwiftShader
//!   took 39 s for a first preview of 46 634 vertices, 71 s for a full
//!   frame of 396 761). Viewers that share one device (the `<hairmesh-viewer>` elements
//!   of a page) share that cap: their full frames queue on the one device,
//!   so six viewers at the whole cap would keep the last waiting minutes.
//!
//! Only one frame is in flight at a time on an adaptive adapter (the
//! viewer waits for the GPU before it submits the next), so a drag after a
//! full frame waits for that frame alone, never for a queue of them.
//! Elsewhere every frame is full and nothing here changes what is drawn.
//! Free of GPU code so that it is tested natively (`tests/viewer_state.rs`).

/// Most vertices the first preview draws, before any frame was measured:
/// about 5 s on SwiftShader on two cores (1 500 strands of 33 points, the
/// default look's shape at a glance).
pub const PREVIEW_VERTICES: u64 = 50_000;

/// Most vertices a full frame draws on a software adapter, however fast it
/// is (the default look's 23 500 strands on a software adapter's canvas).
pub const SOFTWARE_FULL_VERTICES: u64 = 400_000;

/// What a software adapter's full frame may take at its measured pace: the
/// most a still frame is worth waiting for (and keeping the browser's GPU
/// process busy for).
pub const SOFTWARE_FULL_FRAME_MS: f64 = 30_000.0;

/// Most vertices the first full frame on a software adapter draws, before
/// a full frame was measured: about 30 s on SwiftShader on two cores on a
/// slow day.
pub const SOFTWARE_FIRST_FULL_VERTICES: u64 = 150_000;

/// A full frame slower than this makes a hardware adapter adaptive.
pub const SLOW_FRAME_MS: f64 = 100.0;

/// What a preview frame aims to take once the adapter's speed is measured.
pub const PREVIEW_FRAME_MS: f64 = 50.0;

/// How long the view must rest before the full frame is drawn.
pub const REST_DELAY_MS: f64 = 400.0;

/// The two kinds of frame an adaptive adapter draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    /// Fewer strands, while something changes.
    Preview,
    /// The look as it asks to be drawn.
    Full,
}

impl Detail {
    /// The name the page's stats and the overlay's corner use.
    pub fn name(self) -> &'static str {
        match self {
            Detail::Preview => "preview",
            Detail::Full => "full",
        }
    }
}

/// Chooses each frame's [`Detail`] and vertex cap from what changed and
/// what the frames before took.
#[derive(Clone, Debug)]
pub struct DetailControl {
    software: bool,
    /// The last full frame took over [`SLOW_FRAME_MS`].
    slow: bool,
    /// Milliseconds per vertex of the last measured frame.
    ms_per_vertex: Option<f64>,
    /// Milliseconds per vertex of the last measured full frame.
    full_ms_per_vertex: Option<f64>,
    /// When the view, the look or the clock last changed.
    last_change_ms: Option<f64>,
    /// What the last frame submitted drew (`None` before the first).
    drawn: Option<Detail>,
    /// How many viewers draw on this viewer's device (at least 1).
    sharing: u32,
}

impl DetailControl {
    /// The control for an adapter; `software` makes it adaptive from the
    /// first frame.
    pub fn new(software: bool) -> Self {
        DetailControl {
            software,
            slow: false,
            ms_per_vertex: None,
            full_ms_per_vertex: None,
            last_change_ms: None,
            drawn: None,
            sharing: 1,
        }
    }

    /// `viewers` viewers (this one among them) draw on this device: a
    /// software adapter's full frame gets their share of its budget (never
    /// less than a preview).
    pub fn share_device(&mut self, viewers: u32) {
        self.sharing = viewers.max(1);
    }

    /// Whether frames adapt (a software adapter, or slow full frames).
    pub fn adaptive(&self) -> bool {
        self.software || self.slow
    }

    /// The view, the look or the clock changed at `now_ms`.
    pub fn changed(&mut self, now_ms: f64) {
        self.last_change_ms = Some(now_ms);
    }

    /// What a frame drawn at `now_ms` should be.
    pub fn next(&self, now_ms: f64) -> Detail {
        if !self.adaptive() {
            return Detail::Full;
        }
        let resting = self
            .last_change_ms
            .is_none_or(|changed| now_ms - changed >= REST_DELAY_MS);
        if self.drawn.is_some() && resting {
            Detail::Full
        } else {
            Detail::Preview
        }
    }

    /// Milliseconds from `now_ms` until the full frame is due, when the
    /// frame on screen is a preview (`None`: nothing is owed).
    pub fn full_frame_due_in(&self, now_ms: f64) -> Option<f64> {
        if self.drawn != Some(Detail::Preview) {
            return None;
        }
        let since = self.last_change_ms.map_or(REST_DELAY_MS, |t| now_ms - t);
        Some((REST_DELAY_MS - since).max(0.0))
    }

    /// Most vertices a frame of `detail` draws (`None`: no cap).
    pub fn vertex_cap(&self, detail: Detail) -> Option<u64> {
        let full = self.software.then(|| {
            let in_budget = self
                .full_ms_per_vertex
                .map_or(SOFTWARE_FIRST_FULL_VERTICES, |rate| {
                    vertices_in(SOFTWARE_FULL_FRAME_MS, rate)
                })
                .min(SOFTWARE_FULL_VERTICES);
            (in_budget / self.sharing as u64).max(PREVIEW_VERTICES)
        });
        match detail {
            Detail::Full => full,
            Detail::Preview => {
                let measured = self
                    .ms_per_vertex
                    .map_or(PREVIEW_VERTICES, |rate| vertices_in(PREVIEW_FRAME_MS, rate));
                let cap = measured.max(PREVIEW_VERTICES);
                Some(full.map_or(cap, |full| cap.min(full)))
            }
        }
    }

    /// What the last frame submitted drew (`None` before the first).
    pub fn drawn(&self) -> Option<Detail> {
        self.drawn
    }

    /// A frame of `detail` was submitted.
    pub fn submitted(&mut self, detail: Detail) {
        self.drawn = Some(detail);
    }

    /// A frame of `detail` that drew `vertices` took `ms` on the GPU.
    pub fn finished(&mut self, detail: Detail, vertices: u64, ms: f64) {
        if !ms.is_finite() || ms < 0.0 {
            return;
        }
        if vertices > 0 {
            let rate = ms / vertices as f64;
            self.ms_per_vertex = Some(rate);
            if detail == Detail::Full {
                self.full_ms_per_vertex = Some(rate);
            }
        }
        if detail == Detail::Full {
            self.slow = ms > SLOW_FRAME_MS;
        }
    }
}

/// How many vertices `ms` milliseconds draw at `ms_per_vertex`.
fn vertices_in(ms: f64, ms_per_vertex: f64) -> u64 {
    (ms / ms_per_vertex.max(1e-9)).min(u64::MAX as f64 / 2.0) as u64
}
