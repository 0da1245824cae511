"""The suite's root: pytest puts this folder on sys.path, so the shared helpers here
(browser_helpers) import by name from any test folder."""
