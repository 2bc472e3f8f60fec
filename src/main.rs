fn main() -> std::process::ExitCode {
    armviz::cli::run()
}
