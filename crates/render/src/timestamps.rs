//! Reading GPU timestamps back: shared by the frame timer and the per-pass timings.

/// Maps `buffer` (resolved timestamp queries), waits for the GPU and returns its ticks;
/// `None` when the device is lost or the mapping fails (timings are best effort).
pub(crate) fn read_ticks(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Option<Vec<u64>> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .ok()?;
    rx.recv().ok()?.ok()?;
    let ticks = slice
        .get_mapped_range()
        .chunks(8)
        .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    buffer.unmap();
    Some(ticks)
}
