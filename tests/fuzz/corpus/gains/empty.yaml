robots: {}
