fn main() -> std::process::ExitCode {
    gullpath::cli::main()
}
