//! The render engine's error type.

/// What can go wrong while setting up the GPU or rendering.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No GPU adapter (not even a software one) is available.
    #[error(
        "no GPU adapter found (backends {backends}); for headless software rendering install Mesa's lavapipe: `apt-get install mesa-vulkan-drivers`"
    )]
    NoAdapter {
        /// The backends that were searched.
        backends: String,
    },
    /// The adapter refused to create a device.
    #[error("could not create a GPU device on {adapter}: {message}")]
    Device {
        /// Adapter name.
        adapter: String,
        /// The driver's message.
        message: String,
    },
    /// The scene cannot be drawn as given.
    #[error("invalid scene: {0}")]
    InvalidScene(String),
    /// A shader failed to compose or compile.
    #[error("shader {name}: {message}")]
    Shader {
        /// Shader file or variant name.
        name: String,
        /// What went wrong.
        message: String,
    },
    /// Reading pixels back from the GPU failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
    /// The GPU reported a validation or out-of-memory error.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// Writing or reading an image file failed.
    #[error("image file {path}: {message}")]
    Image {
        /// File path.
        path: String,
        /// What went wrong.
        message: String,
    },
}

/// Result with a [`RenderError`].
pub type Result<T, E = RenderError> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_adapter_says_how_to_install_lavapipe() {
        let e = RenderError::NoAdapter {
            backends: "VULKAN".into(),
        };
        assert!(
            e.to_string()
                .contains("apt-get install mesa-vulkan-drivers"),
            "{e}"
        );
    }
}
