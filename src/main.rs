fn main() -> std::process::ExitCode {
    shadetree::cli::main()
}
