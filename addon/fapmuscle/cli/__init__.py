"""`bin/fapmuscle VERB ...`: each verb is a module of this package with add_arguments(parser)
and run(args) -> exit status. Bad input raises fapmuscle.errors.FapmuscleError (exit 2)."""
