// Placeholder translation unit until the sweep driver lands (issue 6).
