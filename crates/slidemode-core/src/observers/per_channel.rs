//! N independent copies of a single-channel block as one vector-valued block (seed 004's
//! diagonal observer gains: one channel per joint).
//!
//! ```
//! use slidemode_core::observers::{DisturbanceObserverInput, ExtendedStateObserver, ExtendedStateObserverParams, PerChannel};
//! use slidemode_core::DiscreteBlock;
//! let eso = |w: f64| ExtendedStateObserver::new(ExtendedStateObserverParams { bandwidth: w, sample_time: 5e-3, initial_state: [0.0, 0.0] });
//! let mut joints = PerChannel::new([eso(100.0).unwrap(), eso(150.0).unwrap()]);
//! let input = DisturbanceObserverInput { measured: 1.0, known: 0.0 };
//! joints.step([input, input]);
//! let out = joints.step([input, input]);
//! assert!(out[1].estimate > out[0].estimate); // the faster channel moved further
//! ```

use crate::{DiscreteBlock, Real};

/// `N` channels of the block `B`, stepped together.
#[derive(Debug, Clone)]
pub struct PerChannel<B, const N: usize> {
    channels: [B; N],
}

impl<B, const N: usize> PerChannel<B, N> {
    /// From already validated channels (`N ≥ 1`, checked at compile time).
    pub fn new(channels: [B; N]) -> Self {
        const { assert!(N > 0, "PerChannel needs at least one channel") };
        PerChannel { channels }
    }

    /// The channels.
    pub fn channels(&self) -> &[B; N] {
        &self.channels
    }
}

impl<T: Real, B: DiscreteBlock<T>, const N: usize> DiscreteBlock<T> for PerChannel<B, N>
where
    [B::State; N]: Copy + PartialEq + core::fmt::Debug,
{
    type Input = [B::Input; N];
    type Output = [B::Output; N];
    type State = [B::State; N];

    fn step(&mut self, input: [B::Input; N]) -> [B::Output; N] {
        let mut i = 0;
        input.map(|x| {
            let out = self.channels[i].step(x);
            i += 1;
            out
        })
    }
    fn reset(&mut self) {
        self.channels.iter_mut().for_each(B::reset);
    }
    /// The first channel's period (all channels of one block share it).
    fn sample_time(&self) -> T {
        self.channels[0].sample_time()
    }
    fn state(&self) -> [B::State; N] {
        core::array::from_fn(|i| self.channels[i].state())
    }
    fn set_state(&mut self, state: [B::State; N]) {
        for (c, s) in self.channels.iter_mut().zip(state) {
            c.set_state(s);
        }
    }
}
