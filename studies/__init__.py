"""Study data generators (seed chapter 6), shared by the decision, tree and acceptance tests."""
