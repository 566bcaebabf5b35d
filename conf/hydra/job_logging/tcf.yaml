# Logs go to stderr and to <run dir>/<job>.log; stdout is kept for the final JSON line.
version: 1
formatters:
  simple:
    format: "[%(asctime)s][%(name)s][%(levelname)s] %(message)s"
handlers:
  console:
    class: logging.StreamHandler
    formatter: simple
    stream: ext://sys.stderr
  file:
    class: logging.FileHandler
    formatter: simple
    filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
root:
  level: INFO
  handlers: [console, file]
disable_existing_loggers: false
loggers:
  # tcf prints its own one-line error; Hydra's "Error executing job with overrides" would repeat it.
  hydra.core.utils:
    level: CRITICAL
