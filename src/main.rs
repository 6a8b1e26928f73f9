//! The `hairmesh` command line; all logic lives in `hairmesh::cli`.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    hairmesh::cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
