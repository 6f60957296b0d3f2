//! Decoding the id pass: which object, instance and group a pixel shows.

/// What is visible at a picked pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PickHit {
    /// Index of the render object in the scene.
    pub object: u32,
    /// Instance index within the object.
    pub instance: u32,
    /// Group id (atom, residue…) of the element hit.
    pub group: u32,
    /// Window depth in `[0, 1]` (0 = near plane).
    pub depth: f32,
}

/// Decodes one `Rgba32Uint` pick texel (object + 1, instance, group, depth bits).
pub fn decode(texel: [u32; 4]) -> Option<PickHit> {
    if texel[0] == 0 {
        return None;
    }
    Some(PickHit {
        object: texel[0] - 1,
        instance: texel[1],
        group: texel[2],
        depth: f32::from_bits(texel[3]),
    })
}

/// Where a mapped pick readback stands: not yet, or the outcome of the map.
type MapState = std::sync::Arc<std::sync::Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>;

/// A pick whose id texel is on its way back from the GPU.
pub struct PendingPick {
    buffer: wgpu::Buffer,
    state: MapState,
}

impl PendingPick {
    /// Copies texel (0, 0) of the `Rgba32Uint` pick texture `tex` and starts mapping it.
    pub fn start(device: &wgpu::Device, queue: &wgpu::Queue, tex: &wgpu::Texture) -> PendingPick {
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pick readback"),
            size: 16,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut enc = device.create_command_encoder(&Default::default());
        enc.copy_texture_to_buffer(
            tex.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT),
                    rows_per_image: Some(1),
                },
            },
            wgpu::Extent3d {
                width: 1,
                height: 1,
                depth_or_array_layers: 1,
            },
        );
        queue.submit([enc.finish()]);
        let state = MapState::default();
        let done = state.clone();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            *done.lock().unwrap_or_else(|p| p.into_inner()) = Some(r);
        });
        PendingPick { buffer, state }
    }

    /// The hit once the GPU delivered it, `None` while it is still in flight. Polls
    /// `device` without blocking (WebGL2 maps only when polled; WebGPU on its own).
    pub fn poll(&self, device: &wgpu::Device) -> Option<crate::Result<Option<PickHit>>> {
        let _ = device.poll(wgpu::PollType::Poll);
        let state = self
            .state
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()?;
        Some(match state {
            Err(e) => Err(crate::RenderError::Readback(e.to_string())),
            Ok(()) => {
                let bytes = self.buffer.slice(..).get_mapped_range();
                let texel: [u32; 4] = std::array::from_fn(|i| {
                    u32::from_le_bytes(bytes[i * 4..i * 4 + 4].try_into().expect("4 bytes"))
                });
                Ok(decode(texel))
            }
        })
    }

    /// Waits for the hit (native only: blocks on the device).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn wait(&self, device: &wgpu::Device) -> crate::Result<Option<PickHit>> {
        device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| crate::RenderError::Readback(e.to_string()))?;
        self.poll(device)
            .unwrap_or_else(|| Err(crate::RenderError::Readback("pick map never ended".into())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn background_is_none() {
        assert_eq!(decode([0, 5, 6, 0]), None);
        let h = decode([3, 1, 7, 0.5f32.to_bits()]).unwrap();
        assert_eq!((h.object, h.instance, h.group, h.depth), (2, 1, 7, 0.5));
    }
}
