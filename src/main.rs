use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = tamshy::cli::Cli::parse();
    match tamshy::cli::main_with(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("tamshy: error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
