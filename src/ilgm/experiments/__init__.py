"""The experiments' input conditions (scenes and affordance codes, the learner each builds)
and their Gymnasium ids. A package (not a namespace) so that the import contract
(pyproject.toml) sees it."""
