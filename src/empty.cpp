// Placeholder for a layer whose folder has no sources yet.
