// Placeholder translation unit until the db layer lands (issue 6).
